// The client of duet's language server: starts `duet lsp` (on standard
// input and output) for the .task files of the workspace and of unsaved
// editors. Everything else (diagnostics, hovers, completion, rename,
// formatting, semantic colours) comes from the server.
'use strict';

const vscode = require('vscode');
const { LanguageClient, TransportKind } = require('vscode-languageclient/node');

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration('duet').get('path', 'duet');
  // The stdio transport passes `--stdio`, which `duet lsp` accepts.
  const server = { command, args: ['lsp'], transport: TransportKind.stdio };
  client = new LanguageClient(
    'duet',
    'duet',
    { run: server, debug: server },
    {
      documentSelector: [
        { scheme: 'file', language: 'duet-task' },
        { scheme: 'untitled', language: 'duet-task' },
      ],
    },
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
