// An in-page confirmation (a <dialog>, not window.confirm: it can be read, styled and tested):
// resolves true when the person confirms, false when they cancel or press Escape.
const $ = (id) => document.getElementById(id);

// question: what is asked; action: the confirming button's label ("Delete", "Overwrite").
export function confirmAction(question, action) {
  const dialog = $('confirm-dialog');
  $('confirm-question').textContent = question;
  $('confirm-yes').textContent = action;
  return new Promise((resolve) => {
    dialog.addEventListener('close', () => resolve(dialog.returnValue === 'yes'), { once: true });
    dialog.returnValue = '';
    dialog.showModal();
  });
}
