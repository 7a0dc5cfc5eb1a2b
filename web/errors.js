// Shows a refused request's message next to the field the server named ("step_period",
// "zmp_schedule[2].x", ...), or in the section's general error line when it named none we show,
// in the page's own terms: "ZMP row 3 x", not "zmp_schedule[2].x"; "not a number", not "got null".

const NAMES = { step_period: 'step period', step_length: 'step length' };

// The server's message as the page names things: rows from 1 as the editor numbers them, fields
// as their labels say, an empty number field as what it is.
export function inPageTerms(message) {
  return message
    .replace(/(\S+) must be a number, got null/g, '$1: not a number')
    .replace(/zmp_schedule\[(\d+)\](?:\.(until|x|y))?/g, (m, i, key) => `ZMP row ${Number(i) + 1}${key ? ` ${key}` : ''}`)
    .replace(/\b(step_period|step_length)\b/g, (name) => NAMES[name]);
}

// Where a field's message goes inside `section`: the element marked data-field="NAME", else the
// general line (data-field="").
function slotFor(section, field) {
  const base = field.replace(/(\[\d+\]|\.).*$/, '');  // zmp_schedule[2].x -> zmp_schedule, noise.cop -> noise
  const holder = (field && section.querySelector(`[data-field="${CSS.escape(base)}"]`)) || null;
  return holder?.querySelector('.error') ?? holder?.closest('.field')?.querySelector('.error')
    ?? section.querySelector('.error[data-field=""]');
}

export function clearErrors(section) {
  for (const slot of section.querySelectorAll('.error')) {
    slot.textContent = '';
    delete slot.dataset.code;
  }
  for (const input of section.querySelectorAll('[aria-invalid="true"]')) input.removeAttribute('aria-invalid');
}

// Runs a card's action: its error lines and its status line cleared first, and what the action
// throws shown in the card (next to the field it names, else in the general line).
export async function runInCard(section, status, action) {
  clearErrors(section);
  status.textContent = '';
  try {
    await action();
  } catch (error) {
    showError(section, error);
  }
}

// Messages that said the server could not be reached stop being true once it is reached again.
export function clearUnreachable(root) {
  for (const slot of root.querySelectorAll('.error[data-code="unreachable"]')) {
    slot.textContent = '';
    delete slot.dataset.code;
  }
}

// error: an ApiError. `inputFor(field)` may return the input to mark invalid; editing that input
// takes the mark and its message away (the next Apply judges the new value).
export function showError(section, error, inputFor = () => null) {
  const field = error.field ?? '';
  const slot = slotFor(section, field);
  slot.textContent = inPageTerms(error.message);
  if (error.code) slot.dataset.code = error.code;
  const input = inputFor(field);
  if (!input) return;
  input.setAttribute('aria-invalid', 'true');
  input.addEventListener('input', () => {
    input.removeAttribute('aria-invalid');
    if (!section.querySelector('[aria-invalid="true"]')) slot.textContent = '';
  }, { once: true });
}
