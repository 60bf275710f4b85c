// Talking to the designer's server. Every answer is {ok, data} or {ok: false, error, kind, status}:
// errors are the server's one-line messages ("SOURCE: PATH: REASON"), never a traceback.

async function answer(response) {
  const type = response.headers.get("content-type") || "";
  if (response.ok) {
    const attachment = (response.headers.get("content-disposition") || "").startsWith("attachment");
    if (type.includes("application/json") && !attachment) return { ok: true, data: await response.json(), status: response.status };
    return { ok: true, blob: await response.blob(), status: response.status,
      filename: filenameOf(response.headers.get("content-disposition")) };
  }
  let body = null;
  try { body = type.includes("application/json") ? await response.json() : null; } catch { body = null; }
  return { ok: false, status: response.status, error: body?.error || `the server answered ${response.status}`,
    kind: body?.kind || "http", body };
}

function filenameOf(disposition) {
  const found = /filename="?([^";]+)"?/.exec(disposition || "");
  return found ? found[1] : null;
}

async function send(method, url, body, type = "application/json", raw = false) {
  try {
    const init = { method, headers: {} };
    if (body !== undefined) {
      init.headers["Content-Type"] = type;
      init.body = raw ? body : JSON.stringify(body);
    }
    return await answer(await fetch(url, init));
  } catch (error) {
    return { ok: false, status: 0, kind: "network", error: "cannot reach the designer's server: is `chacra serve` still running?" };
  }
}

export const get = (url) => send("GET", url);
export const post = (url, body) => send("POST", url, body);
export const put = (url, body) => send("PUT", url, body);
export const del = (url) => send("DELETE", url);
export const upload = (url, data, type) => send("POST", url, data, type, true);

/** Let the browser save a blob under a name. */
export function saveBlob(blob, filename) {
  const url = URL.createObjectURL(blob);
  const link = document.createElement("a");
  link.href = url; link.download = filename || "download";
  document.body.appendChild(link); link.click(); link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 5000);
}
