// Shows a refused request's message next to the field the server named ("step_period",
// "zmp_schedule[2].x", ...), or in the section's general error line when it named none we show.

// Where a field's message goes inside `section`: the element marked data-field="NAME", else the
// general line (data-field="").
function slotFor(section, field) {
  const base = field.replace(/\[\d+\].*$/, '');  // zmp_schedule[2].x -> zmp_schedule
  const holder = (field && section.querySelector(`[data-field="${CSS.escape(base)}"]`)) || null;
  return holder?.querySelector('.error') ?? holder?.closest('.field')?.querySelector('.error')
    ?? section.querySelector('.error[data-field=""]');
}

export function clearErrors(section) {
  for (const slot of section.querySelectorAll('.error')) slot.textContent = '';
  for (const input of section.querySelectorAll('[aria-invalid="true"]')) input.removeAttribute('aria-invalid');
}

// error: an ApiError. `inputFor(field)` may return the input to mark invalid.
export function showError(section, error, inputFor = () => null) {
  const field = error.field ?? '';
  const slot = slotFor(section, field);
  slot.textContent = error.message;
  const input = inputFor(field);
  if (input) input.setAttribute('aria-invalid', 'true');
}
