// The server's access token (api.md "Access"): asked for once, when the server first refuses a
// change with 401, then kept in this browser (localStorage) and sent with every change until
// the server refuses it. Watching needs no token, so a page that only watches never asks.
const KEY = 'bopbop.token';
const $ = (id) => document.getElementById(id);

let asking = null;  // one dialog for every request refused at the same time

export const savedToken = () => localStorage.getItem(KEY) ?? '';

export function keepToken(token) {
  localStorage.setItem(KEY, token);
}

export function forgetToken() {
  localStorage.removeItem(KEY);
}

// The token the person types, or null when they cancel. `refused`: the last one was wrong.
export function askForToken(refused) {
  asking ??= new Promise((resolve) => {
    const dialog = $('token-dialog');
    const input = $('token-input');
    $('token-refused').hidden = !refused;
    input.value = '';
    dialog.addEventListener('close', () => {
      asking = null;
      resolve(dialog.returnValue === 'ok' && input.value ? input.value : null);
    }, { once: true });
    dialog.returnValue = '';
    dialog.showModal();
  });
  return asking;
}
