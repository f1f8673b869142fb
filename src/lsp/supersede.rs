//! Requests that later messages of the same batch make pointless: one the client cancelled
//! (`$/cancelRequest`), and one about a document that a later change edits (its positions
//! are of a text that is gone). They are answered with the protocol's errors for that
//! instead of being worked out.

use std::collections::BTreeMap;

use lsp_server::{ErrorCode, Message};
use serde_json::Value;

use super::overlay::Paths;

/// For each request of `batch` (by index) that is superseded, the error code to answer.
pub fn stale(batch: &[Message], _paths: &Paths) -> BTreeMap<usize, ErrorCode> {
    let mut out = BTreeMap::new();
    for (i, m) in batch.iter().enumerate() {
        let Message::Request(r) = m else { continue };
        let uri = document_of(&r.params);
        for later in &batch[i + 1..] {
            let Message::Notification(n) = later else { continue };
            let code = match n.method.as_str() {
                "$/cancelRequest" if n.params.get("id").is_some_and(|id| same_id(id, &r.id)) => {
                    ErrorCode::RequestCanceled
                }
                "textDocument/didChange" | "textDocument/didClose"
                    if uri.is_some() && document_of(&n.params) == uri =>
                {
                    ErrorCode::ContentModified
                }
                _ => continue,
            };
            out.insert(i, code);
            break;
        }
    }
    out
}

fn document_of(params: &Value) -> Option<&str> {
    params.get("textDocument")?.get("uri")?.as_str()
}

fn same_id(id: &Value, request: &lsp_server::RequestId) -> bool {
    serde_json::to_value(request).is_ok_and(|r| &r == id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use lsp_server::{Notification, Request};
    use serde_json::json;

    #[test]
    fn cancelled_and_edited_requests_are_stale() {
        let doc = json!({"textDocument": {"uri": "file:///a.ron"}, "position": {"line": 0, "character": 0}});
        let other = json!({"textDocument": {"uri": "file:///b.ron"}, "position": {"line": 0, "character": 0}});
        let request =
            |id: i32, p: &Value| Message::Request(Request::new(id.into(), "textDocument/hover".into(), p.clone()));
        let notify = |m: &str, p: Value| Message::Notification(Notification::new(m.into(), p));
        let batch = [
            request(1, &doc),
            request(2, &other),
            request(3, &doc),
            notify("$/cancelRequest", json!({"id": 3})),
            notify(
                "textDocument/didChange",
                json!({"textDocument": {"uri": "file:///a.ron", "version": 2}, "contentChanges": []}),
            ),
            request(4, &doc),
        ];
        let stale = stale(&batch, &Paths { root: "/".into() });
        let codes: Vec<(usize, i32)> = stale.into_iter().map(|(i, c)| (i, c as i32)).collect();
        // 1 is edited away, 3 cancelled; 2 is of another document and 4 comes after the edit.
        assert_eq!(codes, [(0, ErrorCode::ContentModified as i32), (2, ErrorCode::RequestCanceled as i32)]);
    }
}
