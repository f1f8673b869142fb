// Starts `tidegraph lsp` for the workspace's graph, scene and WGSL files.
const vscode = require('vscode');
const { LanguageClient } = require('vscode-languageclient/node');

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration('tidegraph');
  const server = { command: config.get('path', 'tidegraph'), args: ['lsp'] };
  client = new LanguageClient('tidegraph', 'tidegraph', { run: server, debug: server }, {
    documentSelector: [
      { scheme: 'file', language: 'ron' },
      { scheme: 'file', language: 'wgsl' },
    ],
    initializationOptions: { tidegraph: { size: config.get('size', '1280x720') } },
  });
  context.subscriptions.push({ dispose: () => client && client.stop() });
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
