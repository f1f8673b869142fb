//! JSON-RPC over a byte stream, framed by `Content-Length` headers. lsp-server's own stdio
//! transport ends the connection on the first message that is not JSON; a server must keep
//! serving, so this reader answers such a message with the JSON-RPC error it calls for
//! (`-32700` parse error, `-32600` invalid request) and reads on.

use std::io::{self, BufRead, Write};
use std::thread;

use crossbeam_channel::{bounded, unbounded, Receiver, Sender};
use lsp_server::{Connection, Message};
use serde_json::{json, Value};

/// JSON-RPC's code for text that is not JSON.
const PARSE_ERROR: i64 = -32700;
/// JSON-RPC's code for JSON that is not a request, a response or a notification.
const INVALID_REQUEST: i64 = -32600;

/// What the reader found in one frame.
enum Frame {
    /// A message.
    Message(Message),
    /// A frame to answer with an error: its id where it had one, the code and why.
    Invalid(Value, i64, String),
}

/// A connection over `input` and `output` (stdin and stdout for `tidegraph lsp`), with the
/// threads that read and write; the writer ends when every sender is dropped.
pub fn connect(
    input: impl BufRead + Send + 'static,
    output: impl Write + Send + 'static,
) -> (Connection, [thread::JoinHandle<()>; 2]) {
    // Unbounded towards the server, so that it sees every message that has arrived and can
    // drop requests that later ones supersede.
    let (to_server, from_client) = unbounded::<Message>();
    let (to_client, outgoing) = bounded::<Message>(16);
    // Errors about frames go out through the writer like any other answer.
    let (raw_out, raw_in) = bounded::<Value>(4);
    let reader = thread::spawn(move || read_loop(input, &to_server, &raw_out));
    let writer = thread::spawn(move || write_loop(output, &outgoing, &raw_in));
    (Connection { sender: to_client, receiver: from_client }, [reader, writer])
}

fn read_loop(mut input: impl BufRead, to_server: &Sender<Message>, raw: &Sender<Value>) {
    loop {
        match read_frame(&mut input) {
            Ok(Some(Frame::Message(m))) => {
                let exit = matches!(&m, Message::Notification(n) if n.method == "exit");
                if to_server.send(m).is_err() || exit {
                    return;
                }
            }
            Ok(Some(Frame::Invalid(id, code, why))) => {
                let answer = json!({"jsonrpc": "2.0", "id": id, "error": {"code": code, "message": why}});
                if raw.send(answer).is_err() {
                    return;
                }
            }
            // The stream ended (or broke): the server sees the channel close.
            Ok(None) | Err(_) => return,
        }
    }
}

/// Reads one frame: headers up to a blank line, then `Content-Length` bytes. A frame
/// without a length is skipped as a parse error; `None` at the end of the stream.
fn read_frame(input: &mut impl BufRead) -> io::Result<Option<Frame>> {
    let mut length = None;
    let mut line = String::new();
    loop {
        line.clear();
        if input.read_line(&mut line)? == 0 {
            return Ok(None);
        }
        let header = line.trim_end_matches(['\r', '\n']);
        if header.is_empty() {
            if length.is_some() {
                break;
            }
            // A blank line before any header: noise between frames.
            continue;
        }
        if let Some((name, value)) = header.split_once(':') {
            if name.trim().eq_ignore_ascii_case("content-length") {
                length = value.trim().parse::<usize>().ok();
            }
        }
    }
    let mut body = vec![0; length.unwrap_or(0)];
    input.read_exact(&mut body)?;
    Ok(Some(parse(&body)))
}

/// A frame's body as a message, or the error that answers it.
fn parse(body: &[u8]) -> Frame {
    let value: Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => return Frame::Invalid(Value::Null, PARSE_ERROR, format!("not JSON: {e}")),
    };
    let id = value.get("id").cloned().unwrap_or(Value::Null);
    // Neither a method nor a result or error: lsp-server would read it as a response.
    let has = |k: &str| value.get(k).is_some();
    if !has("method") && !has("result") && !has("error") {
        return Frame::Invalid(id, INVALID_REQUEST, "no `method`, `result` or `error`".to_owned());
    }
    match serde_json::from_value::<Message>(value) {
        Ok(m) => Frame::Message(m),
        Err(e) => Frame::Invalid(id, INVALID_REQUEST, format!("not a JSON-RPC request, response or notification: {e}")),
    }
}

fn write_loop(mut output: impl Write, messages: &Receiver<Message>, raw: &Receiver<Value>) {
    loop {
        let written = crossbeam_channel::select! {
            recv(messages) -> m => match m {
                Ok(m) => m.write(&mut output),
                Err(_) => return,
            },
            recv(raw) -> v => match v {
                Ok(v) => write_raw(&mut output, &v),
                // The reader ended; answers may still come.
                Err(_) => {
                    for m in messages {
                        if m.write(&mut output).is_err() {
                            return;
                        }
                    }
                    return;
                }
            },
        };
        if written.is_err() {
            return;
        }
    }
}

fn write_raw(output: &mut impl Write, value: &Value) -> io::Result<()> {
    let text = value.to_string();
    write!(output, "Content-Length: {}\r\n\r\n{text}", text.len())?;
    output.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(body: &str) -> String {
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    #[test]
    fn bad_frames_are_answered_and_reading_goes_on() {
        let stream = [
            frame("{not json"),
            frame(r#"{"jsonrpc":"2.0","id":7,"params":{}}"#),
            "\r\n".to_owned(),
            frame(r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#),
        ]
        .concat();
        let mut input = io::Cursor::new(stream.into_bytes());
        let codes: Vec<_> = std::iter::from_fn(|| read_frame(&mut input).unwrap())
            .map(|f| match f {
                Frame::Invalid(id, code, _) => format!("{id}:{code}"),
                Frame::Message(Message::Notification(n)) => n.method,
                Frame::Message(_) => "other".to_owned(),
            })
            .collect();
        assert_eq!(codes, ["null:-32700", "7:-32600", "initialized"]);
    }
}
