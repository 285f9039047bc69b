//! Frame grammars over HTTP: utterances get frames from the project's grammar,
//! drafts are checked with line and column, and a new grammar re-parses all.

mod common;

use common::TestServer;
use serde_json::json;

const PICKING: &str = "FRAME PICK\n  verb: pick up | take\n  slot OBJECT: [Object]\n[Object]\n  (the)? (shirt | t-shirt) => shirt\n";

#[tokio::test]
async fn utterances_take_their_frames_from_the_project_grammar() {
    let s = TestServer::start().await;
    let (pid, did) = s.project_with_demonstration().await;
    let grammar = s
        .get(&format!("/api/v1/projects/{pid}/frame-grammar"))
        .await
        .json();
    assert_eq!(grammar["is_default"], true);
    assert!(grammar["frames"].as_u64().unwrap() >= 1);

    let utterances = format!("/api/v1/demonstrations/{did}/utterances");
    let fold = s
        .post(&utterances, json!({"start_ms": 0, "end_ms": 1000, "text": "okay, now fold the right sleeve over to the middle"}))
        .await
        .json();
    assert_eq!(fold["verb_frame"]["verb"], "FOLD", "{fold}");
    let args = fold["verb_frame"]["args"].as_array().unwrap();
    assert!(
        args.iter()
            .any(|a| a["role"] == "PART" && a["value"] == "right sleeve"),
        "{fold}"
    );
    let hand = s
        .post(
            &utterances,
            json!({"start_ms": 2000, "end_ms": 3000, "text": "pick up the t-shirt",
                                  "verb_frame": {"verb": "LIFT", "args": []}}),
        )
        .await
        .json();
    assert_eq!(hand["verb_frame"]["verb"], "LIFT", "a given frame is kept");
    let none = s
        .post(
            &utterances,
            json!({"start_ms": 4000, "end_ms": 5000, "text": "hmm"}),
        )
        .await
        .json();
    assert!(none["verb_frame"].is_null(), "unparsed: {none}");

    // Drafts: errors with line and column; nothing saved from a bad PUT.
    let bad = "FRAME PICK\n  slot OBJECT: [Missing]\n";
    let check = s
        .post("/api/v1/frame-grammar/check", json!({"text": bad}))
        .await
        .json();
    assert_eq!(
        (check["ok"].as_bool(), check["line"].as_u64()),
        (Some(false), Some(2)),
        "{check}"
    );
    let refused = s
        .put_json(
            &format!("/api/v1/projects/{pid}/frame-grammar"),
            json!({"text": bad}),
        )
        .await;
    assert_eq!(
        (refused.status, refused.json()["line"].as_u64()),
        (400, Some(2))
    );
    let tried = s
        .post(
            &format!("/api/v1/projects/{pid}/frame-grammar/try"),
            json!({"sentence": "take the shirt", "grammar": PICKING}),
        )
        .await
        .json();
    assert_eq!(tried["text"], "PICK [OBJECT: shirt]");

    // Save the picking grammar and parse everything again.
    let saved = s
        .put_json(
            &format!("/api/v1/projects/{pid}/frame-grammar"),
            json!({"text": PICKING}),
        )
        .await;
    assert_eq!(saved.status, 200, "{}", saved.text());
    assert_eq!(saved.json()["is_default"], false);
    let applied = s
        .post(
            &format!("/api/v1/projects/{pid}/frame-grammar/apply"),
            json!({}),
        )
        .await
        .json();
    assert_eq!(
        (applied["utterances"].as_u64(), applied["parsed"].as_u64()),
        (Some(3), Some(1)),
        "{applied}"
    );
    assert_eq!(
        applied["changed"], 2,
        "the fold loses its frame, the hand-made LIFT becomes PICK"
    );
    let items = s.get(&utterances).await.json()["items"].clone();
    assert!(items[0]["verb_frame"].is_null());
    assert_eq!(items[1]["verb_frame"]["verb"], "PICK");

    // New text is parsed again.
    let u = &items[2];
    let patched = s
        .patch(
            &format!("/api/v1/utterances/{}", u["id"].as_str().unwrap()),
            Some(&format!("\"{}\"", u["revision"])),
            json!({"text": "take the shirt"}),
        )
        .await
        .json();
    assert_eq!(patched["verb_frame"]["verb"], "PICK");

    // Back to the default.
    let reset = s
        .put_json(
            &format!("/api/v1/projects/{pid}/frame-grammar"),
            json!({"text": null}),
        )
        .await
        .json();
    assert_eq!(reset["is_default"], true);
}
