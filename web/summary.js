// The summary of the gait being walked (GET /api/gait and `gait` messages), in the units a
// person reads: W, J/m, degrees, mm.

const DEG = 180 / Math.PI;

const ROWS = [
  ['step period', (g) => `${g.gait.step_period.toFixed(3)} s`],
  ['step length', (g) => `${g.gait.step_length.toFixed(3)} m`],
  ['mean power', (g) => `${g.summary.mean_power.toFixed(2)} W`],
  ['peak power', (g) => `${g.summary.peak_power.toFixed(2)} W`],
  ['energy per metre', (g) => `${g.summary.energy_per_metre.toFixed(2)} J/m`],
  ['energy per step', (g) => `${g.summary.energy_per_step.toFixed(2)} J`],
  ['trunk inclination', (g) => `${(g.summary.trunk_inclination_mean * DEG).toFixed(1)}° mean`],
  ['trunk pitch / roll', (g) => `${(g.summary.trunk_pitch_mean * DEG).toFixed(1)}° mean / ${(g.summary.trunk_roll_max * DEG).toFixed(1)}° max`],
  ['pen excursion', (g) => `${(g.summary.pen_lateral_excursion * 1000).toFixed(1)} mm lateral, ${(g.summary.pen_forward_excursion * 1000).toFixed(1)} mm fore-aft`],
  ['convergence', (g) => (g.summary.converged
    ? `yes, ${g.summary.iterations} iterations, residual ${g.summary.residual.toExponential(1)}`
    : 'no')],
];

export class GaitSummary {
  constructor(list, pendingElement) {
    this.list = list;
    this.pending = pendingElement;
  }

  // solved: {gait, summary, support_foot}
  show(solved) {
    const items = ROWS.map(([name, format]) => {
      const term = document.createElement('dt');
      const value = document.createElement('dd');
      term.textContent = name;
      value.textContent = format(solved);
      return [term, value];
    });
    this.list.replaceChildren(...items.flat());
  }

  // solved: the gait a change is on its way to ({gait, summary, steps, applies?}), or null once
  // it has arrived.
  showPending(solved) {
    const when = (s) => s.applies ?? (s.steps > 1 ? `over the next ${s.steps} steps` : 'at the next step boundary');
    this.pending.textContent = solved
      ? `On its way, ${when(solved)}: T = ${solved.gait.step_period.toFixed(3)} s, L = ${solved.gait.step_length.toFixed(3)} m, ${solved.summary.mean_power.toFixed(2)} W`
      : '';
    this.pending.dataset.kind = solved ? 'warn' : '';
  }
}
