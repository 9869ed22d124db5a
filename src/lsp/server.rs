//! The server's loop: the protocol's life cycle (initialize, shutdown,
//! exit), the open documents with the analysis of their current version,
//! and one handler per request. Each message is handled inside
//! `catch_unwind`: a panic answers the request with an internal error and
//! the server keeps running.

use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

use crossbeam_channel::{Receiver, select};
use lsp_server::{
    Connection, ErrorCode, Message, Notification, Request, RequestId, Response, ResponseError,
};
use lsp_types as lsp;
use lsp_types::Uri;
use serde::de::DeserializeOwned;
use serde_json::Value;

use super::analysis::{self, Analysis, Folder};
use super::planner::{Job, PlanState, Planned, Planner};
use super::{complete, diagnostics, format, hover, navigate, symbols};
use crate::report::Finding;

/// How the session ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// `exit` after `shutdown`, as the protocol asks.
    Clean,
    /// `exit` without `shutdown`, or the client went away.
    Abrupt,
}

/// One open document.
struct Document {
    version: i32,
    folder: Folder,
    analysis: Arc<Analysis>,
    plan: PlanState,
    /// The plan's findings of this version, once it is planned.
    plan_findings: Vec<Finding>,
}

pub struct Server<'c> {
    connection: &'c Connection,
    docs: HashMap<Uri, Document>,
    planner: Planner,
    planned: Receiver<Planned>,
    initialized: bool,
    shutdown: bool,
    /// The client takes edits that name the version they are for.
    versioned_edits: bool,
}

type Answer = Result<Value, ResponseError>;

fn error(code: ErrorCode, message: impl Into<String>) -> ResponseError {
    ResponseError {
        code: code as i32,
        message: message.into(),
        data: None,
    }
}

fn to_value(v: impl serde::Serialize) -> Answer {
    serde_json::to_value(v).map_err(|e| error(ErrorCode::InternalError, e.to_string()))
}

impl<'c> Server<'c> {
    pub fn new(connection: &'c Connection) -> Server<'c> {
        let (done, planned) = crossbeam_channel::unbounded();
        Server {
            connection,
            docs: HashMap::new(),
            planner: Planner::start(done),
            planned,
            initialized: false,
            shutdown: false,
            versioned_edits: false,
        }
    }

    /// Serves until `exit` or until the client goes away.
    pub fn run(mut self) -> Exit {
        loop {
            select! {
                recv(self.connection.receiver) -> message => match message {
                    Ok(m) => {
                        if let Some(exit) = self.message(m) {
                            return exit;
                        }
                    }
                    Err(_) => return Exit::Abrupt,
                },
                recv(self.planned) -> planned => {
                    if let Ok(p) = planned {
                        self.plan_done(p);
                    }
                }
            }
        }
    }

    fn send(&self, message: impl Into<Message>) {
        let _ = self.connection.sender.send(message.into());
    }

    /// Handles one message; `Some` when the session is over.
    fn message(&mut self, message: Message) -> Option<Exit> {
        match message {
            Message::Request(r) => self.request(r),
            Message::Notification(n) if n.method == "exit" => {
                return Some(if self.shutdown {
                    Exit::Clean
                } else {
                    Exit::Abrupt
                });
            }
            Message::Notification(n) => {
                let method = n.method.clone();
                let handled = catch_unwind(AssertUnwindSafe(|| self.notification(n)));
                if handled.is_err() {
                    eprintln!(
                        "duet lsp: `{method}` stopped on an unexpected condition; the server goes on"
                    );
                }
            }
            Message::Response(_) => {} // the server sends no requests
        }
        None
    }

    fn request(&mut self, r: Request) {
        let id = r.id.clone();
        let answer = if r.method == "initialize" && !self.initialized {
            self.initialize(r.params)
        } else if !self.initialized {
            Err(error(
                ErrorCode::ServerNotInitialized,
                "the server has not been initialized",
            ))
        } else if self.shutdown {
            Err(error(
                ErrorCode::InvalidRequest,
                "the server is shutting down",
            ))
        } else if r.method == "shutdown" {
            self.shutdown = true;
            Ok(Value::Null)
        } else {
            return self.respond(id, |s| s.dispatch(r));
        };
        self.send(response(id, answer));
    }

    /// Answers request `id` with what `f` gives, or with an internal error
    /// when it panics.
    pub(super) fn respond(&mut self, id: RequestId, f: impl FnOnce(&mut Self) -> Answer) {
        let answer = catch_unwind(AssertUnwindSafe(|| f(self))).unwrap_or_else(|_| {
            Err(error(
                ErrorCode::InternalError,
                "duet failed on this request: this is a bug in duet; the server goes on",
            ))
        });
        self.send(response(id, answer));
    }

    fn initialize(&mut self, params: Value) -> Answer {
        let params: lsp::InitializeParams = parse(params)?;
        self.versioned_edits = params
            .capabilities
            .workspace
            .and_then(|w| w.workspace_edit)
            .and_then(|e| e.document_changes)
            .unwrap_or(false);
        self.initialized = true;
        to_value(lsp::InitializeResult {
            capabilities: capabilities(),
            server_info: Some(lsp::ServerInfo {
                name: "duet".into(),
                version: Some(env!("CARGO_PKG_VERSION").into()),
            }),
        })
    }

    fn dispatch(&mut self, r: Request) -> Answer {
        let p = r.params;
        match r.method.as_str() {
            "textDocument/hover" => self.hover(parse(p)?),
            "textDocument/completion" => self.completion(parse(p)?),
            "textDocument/definition" => self.definition(parse(p)?),
            "textDocument/references" => self.references(parse(p)?),
            "textDocument/prepareRename" => self.prepare_rename(parse(p)?),
            "textDocument/rename" => self.rename(parse(p)?),
            "textDocument/documentSymbol" => self.document_symbols(parse(p)?),
            "textDocument/semanticTokens/full" => self.semantic_tokens(parse(p)?),
            "textDocument/formatting" => self.formatting(parse(p)?),
            other => Err(error(
                ErrorCode::MethodNotFound,
                format!("duet does not answer `{other}`"),
            )),
        }
    }

    fn notification(&mut self, n: Notification) {
        if !self.initialized {
            return;
        }
        match n.method.as_str() {
            "textDocument/didOpen" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidOpenTextDocumentParams>(n.params) {
                    let d = p.text_document;
                    let folder = analysis::folder_of(d.uri.as_str());
                    self.update(d.uri, d.version, d.text, folder);
                }
            }
            "textDocument/didChange" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidChangeTextDocumentParams>(n.params)
                {
                    self.change(p);
                }
            }
            "textDocument/didClose" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidCloseTextDocumentParams>(n.params) {
                    let uri = p.text_document.uri;
                    self.planner.cancel(&uri);
                    self.docs.remove(&uri);
                    self.publish(&uri, None, Vec::new());
                }
            }
            _ => {} // `initialized`, `$/cancelRequest` (requests are answered at once), ...
        }
    }

    fn change(&mut self, p: lsp::DidChangeTextDocumentParams) {
        let uri = p.text_document.uri;
        let Some(doc) = self.docs.get(&uri) else {
            return;
        };
        // An older version than the one held is stale: the newest text wins.
        if p.text_document.version < doc.version {
            return;
        }
        let mut text = doc.analysis.text.clone();
        for change in p.content_changes {
            match change.range {
                None => text = change.text,
                Some(range) => {
                    // Not asked for (the server syncs whole documents), but
                    // taken if a client sends it.
                    let lines = super::text::Lines::new(&text);
                    let span = lines.span(&text, range);
                    text.replace_range(span.range(), &change.text);
                }
            }
        }
        let folder = doc.folder.clone();
        self.update(uri, p.text_document.version, text, folder);
    }

    /// Analyzes a new version, publishes its check's findings and sends it
    /// to be planned if it checks clean.
    fn update(&mut self, uri: Uri, version: i32, text: String, folder: Folder) {
        let analysis = Arc::new(analysis::analyze(text, &folder));
        let plan = match &analysis.program {
            Some(program) => {
                self.planner.submit(Job {
                    uri: uri.clone(),
                    version,
                    program: Arc::clone(program),
                    robot: Arc::clone(&analysis.robot),
                });
                PlanState::Planning
            }
            None => {
                self.planner.cancel(&uri);
                PlanState::NotPlanned
            }
        };
        let published = diagnostics::all(&analysis.findings, &uri, &analysis.text, &analysis.lines);
        self.publish(&uri, Some(version), published);
        self.docs.insert(
            uri,
            Document {
                version,
                folder,
                analysis,
                plan,
                plan_findings: Vec::new(),
            },
        );
    }

    /// A plan is done: published only if its document is still at the
    /// version planned.
    fn plan_done(&mut self, p: Planned) {
        let Some(doc) = self.docs.get_mut(&p.uri) else {
            return;
        };
        if doc.version != p.version || doc.analysis.program.is_none() {
            return; // stale: a newer version is checked or being planned
        }
        doc.plan = PlanState::Done(Arc::new(p.summary));
        doc.plan_findings = p.findings;
        let mut findings = doc.analysis.findings.clone();
        findings.extend(doc.plan_findings.iter().cloned());
        crate::report::sort(&mut findings);
        let a = Arc::clone(&doc.analysis);
        let published = diagnostics::all(&findings, &p.uri, &a.text, &a.lines);
        self.publish(&p.uri, Some(p.version), published);
    }

    fn publish(&self, uri: &Uri, version: Option<i32>, diagnostics: Vec<lsp::Diagnostic>) {
        let params = lsp::PublishDiagnosticsParams {
            uri: uri.clone(),
            diagnostics,
            version,
        };
        self.send(Notification::new(
            "textDocument/publishDiagnostics".into(),
            params,
        ));
    }

    fn doc(&self, uri: &Uri) -> Result<&Document, ResponseError> {
        self.docs.get(uri).ok_or_else(|| {
            error(
                ErrorCode::InvalidParams,
                format!("`{}` is not open", uri.as_str()),
            )
        })
    }

    /// The document and byte offset of a position in it.
    fn at(&self, p: &lsp::TextDocumentPositionParams) -> Result<(&Document, usize), ResponseError> {
        let doc = self.doc(&p.text_document.uri)?;
        let a = &doc.analysis;
        Ok((doc, a.lines.offset(&a.text, p.position)))
    }

    fn hover(&self, p: lsp::HoverParams) -> Answer {
        let (doc, offset) = self.at(&p.text_document_position_params)?;
        let a = &doc.analysis;
        let found = hover::hover(a, &doc.plan, offset).map(|(text, span)| lsp::Hover {
            contents: lsp::HoverContents::Markup(lsp::MarkupContent {
                kind: lsp::MarkupKind::Markdown,
                value: text,
            }),
            range: Some(a.lines.range(&a.text, span)),
        });
        to_value(found)
    }

    fn completion(&self, p: lsp::CompletionParams) -> Answer {
        let (doc, offset) = self.at(&p.text_document_position)?;
        let items = complete::complete(&doc.analysis, offset);
        to_value(lsp::CompletionResponse::Array(items))
    }

    fn location(&self, uri: &Uri, a: &Analysis, span: crate::span::Span) -> lsp::Location {
        lsp::Location::new(uri.clone(), a.lines.range(&a.text, span))
    }

    fn definition(&self, p: lsp::GotoDefinitionParams) -> Answer {
        let (doc, offset) = self.at(&p.text_document_position_params)?;
        let uri = &p.text_document_position_params.text_document.uri;
        let found = navigate::definition(&doc.analysis, offset)
            .map(|s| lsp::GotoDefinitionResponse::Scalar(self.location(uri, &doc.analysis, s)));
        to_value(found)
    }

    fn references(&self, p: lsp::ReferenceParams) -> Answer {
        let (doc, offset) = self.at(&p.text_document_position)?;
        let uri = &p.text_document_position.text_document.uri;
        let spans = navigate::references(&doc.analysis, offset, p.context.include_declaration);
        let found: Vec<lsp::Location> = spans
            .into_iter()
            .map(|s| self.location(uri, &doc.analysis, s))
            .collect();
        to_value(found)
    }

    fn prepare_rename(&self, p: lsp::TextDocumentPositionParams) -> Answer {
        let (doc, offset) = self.at(&p)?;
        let a = &doc.analysis;
        let (span, decl) =
            navigate::prepare_rename(a, offset).map_err(|e| error(ErrorCode::RequestFailed, e))?;
        to_value(lsp::PrepareRenameResponse::RangeWithPlaceholder {
            range: a.lines.range(&a.text, span),
            placeholder: decl.name.clone(),
        })
    }

    fn rename(&self, p: lsp::RenameParams) -> Answer {
        let (doc, offset) = self.at(&p.text_document_position)?;
        let a = &doc.analysis;
        let uri = p.text_document_position.text_document.uri.clone();
        let spans = navigate::rename(a, offset, &p.new_name)
            .map_err(|e| error(ErrorCode::RequestFailed, e))?;
        let edits: Vec<lsp::TextEdit> = spans
            .into_iter()
            .map(|s| lsp::TextEdit::new(a.lines.range(&a.text, s), p.new_name.clone()))
            .collect();
        to_value(self.edit(uri, doc.version, edits))
    }

    /// A workspace edit of one document, naming the version it was made
    /// for where the client takes that (it refuses it for another).
    fn edit(&self, uri: Uri, version: i32, edits: Vec<lsp::TextEdit>) -> lsp::WorkspaceEdit {
        if self.versioned_edits {
            let edit = lsp::TextDocumentEdit {
                text_document: lsp::OptionalVersionedTextDocumentIdentifier {
                    uri,
                    version: Some(version),
                },
                edits: edits.into_iter().map(lsp::OneOf::Left).collect(),
            };
            lsp::WorkspaceEdit {
                document_changes: Some(lsp::DocumentChanges::Edits(vec![edit])),
                ..lsp::WorkspaceEdit::default()
            }
        } else {
            lsp::WorkspaceEdit::new(HashMap::from([(uri, edits)]))
        }
    }

    fn document_symbols(&self, p: lsp::DocumentSymbolParams) -> Answer {
        let doc = self.doc(&p.text_document.uri)?;
        to_value(lsp::DocumentSymbolResponse::Nested(symbols::outline(
            &doc.analysis,
        )))
    }

    fn semantic_tokens(&self, p: lsp::SemanticTokensParams) -> Answer {
        let doc = self.doc(&p.text_document.uri)?;
        to_value(lsp::SemanticTokensResult::Tokens(lsp::SemanticTokens {
            result_id: None,
            data: symbols::tokens(&doc.analysis),
        }))
    }

    fn formatting(&self, p: lsp::DocumentFormattingParams) -> Answer {
        let doc = self.doc(&p.text_document.uri)?;
        let edits = format::edits(&doc.analysis).map_err(|e| error(ErrorCode::RequestFailed, e))?;
        to_value(edits)
    }
}

fn response(id: RequestId, answer: Answer) -> Response {
    Response {
        id,
        response_result: answer,
    }
}

fn parse<T: DeserializeOwned>(params: Value) -> Result<T, ResponseError> {
    serde_json::from_value(params).map_err(|e| {
        error(
            ErrorCode::InvalidParams,
            format!("the parameters cannot be read: {e}"),
        )
    })
}

fn capabilities() -> lsp::ServerCapabilities {
    lsp::ServerCapabilities {
        position_encoding: Some(lsp::PositionEncodingKind::UTF16),
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Kind(
            lsp::TextDocumentSyncKind::FULL,
        )),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(vec![" ".into(), ".".into()]),
            ..lsp::CompletionOptions::default()
        }),
        definition_provider: Some(lsp::OneOf::Left(true)),
        references_provider: Some(lsp::OneOf::Left(true)),
        rename_provider: Some(lsp::OneOf::Right(lsp::RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: lsp::WorkDoneProgressOptions::default(),
        })),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        semantic_tokens_provider: Some(
            lsp::SemanticTokensServerCapabilities::SemanticTokensOptions(
                lsp::SemanticTokensOptions {
                    legend: symbols::legend(),
                    range: Some(false),
                    full: Some(lsp::SemanticTokensFullOptions::Bool(true)),
                    work_done_progress_options: lsp::WorkDoneProgressOptions::default(),
                },
            ),
        ),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        ..lsp::ServerCapabilities::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_answers_an_internal_error_and_the_server_goes_on() {
        let (server_side, client_side) = Connection::memory();
        let mut server = Server::new(&server_side);
        server.respond(RequestId::from(1), |_| panic!("a bug in a handler"));
        server.respond(RequestId::from(2), |_| Ok(Value::Bool(true)));
        let answers: Vec<Message> = client_side.receiver.try_iter().collect();
        match answers.as_slice() {
            [Message::Response(first), Message::Response(second)] => {
                assert_eq!(first.id, RequestId::from(1));
                let e = first.response_result.as_ref().expect_err("an error");
                assert_eq!(e.code, ErrorCode::InternalError as i32);
                assert_eq!(
                    second.response_result.as_ref().ok(),
                    Some(&Value::Bool(true))
                );
            }
            other => panic!("{other:?}"),
        }
    }
}
