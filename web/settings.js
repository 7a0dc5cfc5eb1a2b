// Settings kept in localStorage so that a reload finds the camera and view the person left.
// A private window or a full quota must not break the page: reads fall back to the default,
// failed writes are dropped.

const PREFIX = 'bopbop.';

export function load(key, fallback) {
  try {
    const text = localStorage.getItem(PREFIX + key);
    return text === null ? fallback : JSON.parse(text);
  } catch {
    return fallback;
  }
}

export function save(key, value) {
  try {
    localStorage.setItem(PREFIX + key, JSON.stringify(value));
  } catch {
    // Storage refused (quota, privacy mode): the setting lives only as long as the page.
  }
}
