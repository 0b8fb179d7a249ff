// REST calls with the API token: a 401 asks the user for the token once and retries.
let token = sessionStorage.getItem('drift-token') || '';
let askToken = null;  // set by the page: () => Promise<string>

export function setTokenPrompt(fn) { askToken = fn; }
export function currentToken() { return token; }

export class ApiError extends Error {
  constructor(status, code, message) { super(message); this.status = status; this.code = code; }
}

async function errorOf(res) {
  try {
    const j = await res.json();
    if (j.error) return new ApiError(res.status, j.error.code, j.error.message);
  } catch { /* not JSON */ }
  return new ApiError(res.status, 'http_' + res.status, `HTTP ${res.status}`);
}

export async function request(path, init = {}, retried = false) {
  const headers = new Headers(init.headers || {});
  if (token) headers.set('Authorization', 'Bearer ' + token);
  const res = await fetch(path, { ...init, headers });
  if (res.status === 401 && !retried && askToken) {
    token = await askToken();
    sessionStorage.setItem('drift-token', token);
    return request(path, init, true);
  }
  if (!res.ok) throw await errorOf(res);
  return res;
}

export const getJson = async (path) => (await request(path)).json();
export const postJson = async (path, body) =>
  (await request(path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) })).json();
export const getBytes = async (path) => new Uint8Array(await (await request(path)).arrayBuffer());

// An upload with transfer progress (fetch cannot report it): onProgress(fraction).
export function upload(path, body, onProgress, retried = false) {
  return new Promise((resolve, reject) => {
    const xhr = new XMLHttpRequest();
    xhr.open('POST', path);
    if (token) xhr.setRequestHeader('Authorization', 'Bearer ' + token);
    xhr.setRequestHeader('Content-Type', 'application/octet-stream');
    xhr.upload.onprogress = (e) => { if (e.lengthComputable) onProgress(e.loaded / e.total); };
    xhr.onerror = () => reject(new ApiError(0, 'network', 'the upload failed: connection lost'));
    xhr.onload = async () => {
      let j = null;
      try { j = JSON.parse(xhr.responseText); } catch { /* not JSON */ }
      if (xhr.status === 401 && !retried && askToken) {
        token = await askToken();
        sessionStorage.setItem('drift-token', token);
        upload(path, body, onProgress, true).then(resolve, reject);
      } else if (xhr.status >= 200 && xhr.status < 300) resolve(j);
      else reject(new ApiError(xhr.status, j?.error?.code || 'http_' + xhr.status, j?.error?.message || `HTTP ${xhr.status}`));
    };
    xhr.send(body);
  });
}
