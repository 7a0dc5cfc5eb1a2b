// The REST API of api.md over fetch. Every failure becomes an ApiError carrying the server's
// own code, message and field, so that a control can show exactly what the server said.
import { askForToken, forgetToken, keepToken, savedToken } from './token.js';

export class ApiError extends Error {
  constructor(status, { code = 'error', message = 'request failed', field = '' } = {}, retryAfter = NaN) {
    super(message);
    this.status = status;  // 0: the server could not be reached
    this.code = code;
    this.field = field;
    this.retryAfter = retryAfter;  // s, from a 429's Retry-After header (NaN without one)
  }
}

// A change the server refuses for want of its access token (401) asks for the token and is
// sent again with it; cancelling the question gives the 401's error. askToken false: the saved
// token is sent, but a 401 is given back without asking (what the page sends by itself, a
// preview while dragging, must not open a dialog under the pointer).
export async function request(method, path, body, { askToken = true } = {}) {
  let token = savedToken();
  let response = await send(method, path, body, token);
  while (response.status === 401 && askToken) {
    if (token) forgetToken();
    token = await askForToken(Boolean(token));
    if (token === null) break;
    response = await send(method, path, body, token);
    if (response.status !== 401) keepToken(token);
  }
  const text = await response.text();
  let data = null;
  if (text) {
    try {
      data = JSON.parse(text);
    } catch {
      throw new ApiError(response.status, { code: 'bad_response', message: `${method} ${path}: the answer is not JSON` });
    }
  }
  if (!response.ok) {
    throw new ApiError(response.status, data?.error ?? { message: `${method} ${path}: HTTP ${response.status}` },
      Number(response.headers.get('Retry-After') ?? NaN));
  }
  return data;
}

async function send(method, path, body, token) {
  // A GET carries no extra header, so that it matches the page's <link rel="preload"> and reuses it.
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  if (token && method !== 'GET') init.headers.Authorization = `Bearer ${token}`;
  try {
    return await fetch(path, init);
  } catch {
    throw new ApiError(0, { code: 'unreachable', message: 'the server cannot be reached' });
  }
}

export const get = (path) => request('GET', path);
export const put = (path, body) => request('PUT', path, body);
export const post = (path, body, options) => request('POST', path, body, options);
export const del = (path) => request('DELETE', path);
