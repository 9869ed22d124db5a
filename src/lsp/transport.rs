//! The protocol's framing on standard input and output (`Content-Length`
//! headers, then a JSON body), forgiving of a bad client: a body that is
//! not UTF-8 is read with its bad bytes replaced, a body that is not a
//! message is answered (when it names a request id) or skipped, a header
//! that makes no sense is skipped, and reading goes on with the next
//! message. Only the end of the input ends it.

use std::io::{self, BufRead, Read, Write};
use std::thread::JoinHandle;

use crossbeam_channel::{Receiver, Sender};
use lsp_server::{Connection, ErrorCode, Message, RequestId, Response};

/// Largest message body read, bytes: a script at the language's size
/// limit, escaped as JSON, fits several times over.
pub const MAX_MESSAGE: usize = 64 * 1024 * 1024;

/// Longest header line read at once.
const MAX_HEADER_LINE: u64 = 8 * 1024;

/// The threads that read standard input and write standard output.
pub struct Threads {
    writer: JoinHandle<()>,
}

impl Threads {
    /// Waits until every message sent has been written.
    pub fn join(self) {
        let _ = self.writer.join();
    }
}

/// A connection over standard input and output.
pub fn stdio() -> io::Result<(Connection, Threads)> {
    let (to_client, outgoing) = crossbeam_channel::unbounded::<Message>();
    let (incoming, from_client) = crossbeam_channel::unbounded::<Message>();
    let writer = std::thread::Builder::new()
        .name("duet-lsp-write".into())
        .spawn(move || write_all(&outgoing, &mut io::stdout().lock()))?;
    let answer = to_client.clone();
    std::thread::Builder::new()
        .name("duet-lsp-read".into())
        .spawn(move || read_all(&mut io::stdin().lock(), &incoming, &answer))?;
    let connection = Connection {
        sender: to_client,
        receiver: from_client,
    };
    Ok((connection, Threads { writer }))
}

fn write_all(outgoing: &Receiver<Message>, out: &mut impl Write) {
    for message in outgoing {
        if message.write(out).is_err() {
            return; // the client is gone
        }
    }
}

/// Reads messages from `input` until it ends (or an `exit` arrives),
/// sending each to `incoming`; what is not a message is answered on
/// `answer` or skipped.
pub fn read_all(input: &mut impl BufRead, incoming: &Sender<Message>, answer: &Sender<Message>) {
    loop {
        let body = match read_frame(input) {
            Ok(Frame::Body(body)) => body,
            Ok(Frame::Skip(why)) => {
                eprintln!("duet lsp: skipped a message: {why}");
                continue;
            }
            Ok(Frame::End) | Err(_) => return,
        };
        match decode(&body) {
            Decoded::Message(message) => {
                let exit = matches!(&message, Message::Notification(n) if n.method == "exit");
                if incoming.send(message).is_err() || exit {
                    return;
                }
            }
            Decoded::Invalid(id, why) => {
                let response = Response::new_err(id, ErrorCode::InvalidRequest as i32, why);
                if answer.send(response.into()).is_err() {
                    return;
                }
            }
            Decoded::Unreadable(why) => eprintln!("duet lsp: skipped a message: {why}"),
        }
    }
}

enum Decoded {
    Message(Message),
    /// A JSON object with an id that is not a message: answered.
    Invalid(RequestId, String),
    /// Not JSON, or no id to answer: skipped.
    Unreadable(String),
}

fn decode(body: &[u8]) -> Decoded {
    let text = String::from_utf8_lossy(body);
    match serde_json::from_str::<Message>(&text) {
        Ok(message) => Decoded::Message(message),
        Err(e) => {
            let value: Option<serde_json::Value> = serde_json::from_str(&text).ok();
            let id = value
                .as_ref()
                .and_then(|v| v.get("id"))
                .and_then(|id| match id {
                    serde_json::Value::Number(n) => n
                        .as_i64()
                        .and_then(|n| i32::try_from(n).ok())
                        .map(RequestId::from),
                    serde_json::Value::String(s) => Some(RequestId::from(s.clone())),
                    _ => None,
                });
            match id {
                Some(id) => Decoded::Invalid(id, format!("not a request duet understands: {e}")),
                None => Decoded::Unreadable(format!("not JSON-RPC: {e}")),
            }
        }
    }
}

enum Frame {
    Body(Vec<u8>),
    Skip(String),
    End,
}

/// Reads one header block and its body.
fn read_frame(input: &mut impl BufRead) -> io::Result<Frame> {
    let mut length: Option<usize> = None;
    let mut headers = 0;
    loop {
        let mut line = Vec::new();
        let n = input
            .by_ref()
            .take(MAX_HEADER_LINE)
            .read_until(b'\n', &mut line)?;
        if n == 0 {
            return Ok(Frame::End);
        }
        while line.last().is_some_and(|b| *b == b'\n' || *b == b'\r') {
            line.pop();
        }
        if line.is_empty() {
            if headers == 0 {
                continue; // blank lines between messages
            }
            break;
        }
        headers += 1;
        // Found anywhere on the line, so that reading finds its feet again
        // after a body that was not framed as it said.
        let text = String::from_utf8_lossy(&line);
        let lower = text.to_ascii_lowercase();
        if let Some(at) = lower.rfind("content-length:") {
            length = text[at + "content-length:".len()..].trim().parse().ok();
        }
    }
    let Some(length) = length else {
        return Ok(Frame::Skip(
            "its header has no readable Content-Length".into(),
        ));
    };
    if length > MAX_MESSAGE {
        io::copy(&mut input.by_ref().take(length as u64), &mut io::sink())?;
        return Ok(Frame::Skip(format!(
            "it is {length} bytes long, more than the {MAX_MESSAGE} read"
        )));
    }
    let mut body = vec![0; length];
    match input.read_exact(&mut body) {
        Ok(()) => Ok(Frame::Body(body)),
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => Ok(Frame::End),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(body: &[u8]) -> Vec<u8> {
        let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
        out.extend_from_slice(body);
        out
    }

    #[test]
    fn bad_messages_are_answered_or_skipped_and_reading_goes_on() {
        let mut input = Vec::new();
        // Not UTF-8 inside a string: read with the byte replaced.
        input.extend(frame(
            b"{\"jsonrpc\":\"2.0\",\"method\":\"a\",\"params\":\"x\xffy\"}",
        ));
        // Not a message, with an id: answered.
        input.extend(frame(b"{\"jsonrpc\":\"2.0\",\"id\":7}"));
        // Not JSON at all; then no Content-Length; then too long to read.
        input.extend(frame(b"{{{"));
        input.extend(b"Content-Type: x\r\n\r\n");
        input.extend(format!("Content-Length: {}\r\n\r\n", MAX_MESSAGE + 1).into_bytes());
        input.extend(vec![b' '; MAX_MESSAGE + 1]);
        input.extend(frame(b"{\"jsonrpc\":\"2.0\",\"method\":\"b\"}"));
        let (incoming, received) = crossbeam_channel::unbounded();
        let (answer, answered) = crossbeam_channel::unbounded();
        read_all(&mut io::Cursor::new(input), &incoming, &answer);
        let methods: Vec<(String, serde_json::Value)> = received
            .try_iter()
            .map(|m| match m {
                Message::Notification(n) => (n.method, n.params),
                other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(
            methods,
            vec![
                ("a".to_string(), serde_json::json!("x\u{fffd}y")),
                ("b".to_string(), serde_json::Value::Null)
            ]
        );
        let answers: Vec<Message> = answered.try_iter().collect();
        assert_eq!(answers.len(), 1);
        assert!(
            matches!(&answers[0], Message::Response(r) if r.id == RequestId::from(7) && r.response_result.is_err()),
            "{answers:?}"
        );
    }
}
