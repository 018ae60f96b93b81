// The extension's glue, with VS Code and the language client replaced by
// recording fakes (no editor runs here): it starts `srmc lsp` (or the
// configured binary) for `.srm` documents, says how to fix a server that
// does not start, and stops it on deactivation.

const { test } = require("node:test");
const assert = require("node:assert/strict");
const Module = require("node:module");

/** Loads extension.js against fakes; returns it and what the fakes saw. */
function load({ serverPath, startFails }) {
  const seen = { clients: [], errors: [], stopped: 0 };
  const vscode = {
    workspace: {
      getConfiguration: (section) => ({
        get: (key) => (section === "srm" && key === "server.path" ? serverPath : undefined),
      }),
      onDidChangeConfiguration: () => ({ dispose() {} }),
    },
    window: {
      showErrorMessage: (m) => seen.errors.push(m),
      showInformationMessage: () => {},
    },
  };
  class LanguageClient {
    constructor(id, name, server, client) {
      seen.clients.push({ id, name, server, client });
    }
    start() {
      return startFails ? Promise.reject(new Error("spawn srmc ENOENT")) : Promise.resolve();
    }
    stop() {
      seen.stopped += 1;
      return Promise.resolve();
    }
  }
  const original = Module._load;
  Module._load = function (request, ...rest) {
    if (request === "vscode") return vscode;
    if (request === "vscode-languageclient/node") return { LanguageClient };
    return original.call(this, request, ...rest);
  };
  try {
    const file = require.resolve("../extension.js");
    delete require.cache[file];
    return { extension: require(file), seen };
  } finally {
    Module._load = original;
  }
}

test("it serves .srm documents with `srmc lsp`", async () => {
  const { extension, seen } = load({ serverPath: undefined, startFails: false });
  const context = { subscriptions: [] };
  await extension.activate(context);
  assert.equal(seen.clients.length, 1);
  const [{ id, server, client }] = seen.clients;
  assert.equal(id, "srm");
  assert.deepEqual(server, { command: "srmc", args: ["lsp"] });
  assert.deepEqual(
    client.documentSelector.map((s) => s.language),
    ["srm", "srm"],
  );
  assert.equal(context.subscriptions.length, 1);
  assert.deepEqual(seen.errors, []);
  await extension.deactivate();
  assert.equal(seen.stopped, 1);
});

test("a configured binary is used, and one that does not start is explained", async () => {
  const { extension, seen } = load({ serverPath: "/opt/srm/bin/srmc", startFails: true });
  await extension.activate({ subscriptions: [] });
  assert.equal(seen.clients[0].server.command, "/opt/srm/bin/srmc");
  assert.equal(seen.errors.length, 1);
  assert.match(seen.errors[0], /could not start `\/opt\/srm\/bin\/srmc lsp` \(spawn srmc ENOENT\)/);
  assert.match(seen.errors[0], /srm\.server\.path/);
});
