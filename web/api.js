// The REST API of api.md over fetch. Every failure becomes an ApiError carrying the server's
// own code, message and field, so that a control can show exactly what the server said.

export class ApiError extends Error {
  constructor(status, { code = 'error', message = 'request failed', field = '' } = {}) {
    super(message);
    this.status = status;  // 0: the server could not be reached
    this.code = code;
    this.field = field;
  }
}

export async function request(method, path, body) {
  // A GET carries no extra header, so that it matches the page's <link rel="preload"> and reuses it.
  const init = { method };
  if (body !== undefined) {
    init.headers = { 'Content-Type': 'application/json' };
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch {
    throw new ApiError(0, { code: 'unreachable', message: 'the server cannot be reached' });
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
  if (!response.ok) throw new ApiError(response.status, data?.error ?? { message: `${method} ${path}: HTTP ${response.status}` });
  return data;
}

export const get = (path) => request('GET', path);
export const put = (path, body) => request('PUT', path, body);
export const post = (path, body) => request('POST', path, body);
export const del = (path) => request('DELETE', path);
