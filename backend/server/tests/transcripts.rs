//! Transcript import over HTTP: each format lands as utterances and label
//! tiers; a malformed file is a 400 naming its line and imports nothing.

mod common;

use common::TestServer;

const EAF: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0">
  <HEADER TIME_UNITS="milliseconds"/>
  <TIME_ORDER>
    <TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="500"/>
    <TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="1500"/>
    <TIME_SLOT TIME_SLOT_ID="ts3" TIME_VALUE="2000"/>
    <TIME_SLOT TIME_SLOT_ID="ts4" TIME_VALUE="3000"/>
  </TIME_ORDER>
  <TIER TIER_ID="speech" LINGUISTIC_TYPE_REF="utt" PARTICIPANT="Ana">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
      <ANNOTATION_VALUE>fold the right sleeve</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>
  <TIER TIER_ID="frame" LINGUISTIC_TYPE_REF="assoc" PARENT_REF="speech">
    <ANNOTATION><REF_ANNOTATION ANNOTATION_ID="a2" ANNOTATION_REF="a1">
      <ANNOTATION_VALUE>FOLD [PART: right sleeve] [POSITION: middle]</ANNOTATION_VALUE></REF_ANNOTATION></ANNOTATION>
  </TIER>
  <TIER TIER_ID="primitive" LINGUISTIC_TYPE_REF="utt">
    <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a3" TIME_SLOT_REF1="ts3" TIME_SLOT_REF2="ts4">
      <ANNOTATION_VALUE>FOLD [PART: left sleeve]</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
  </TIER>
  <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="utt" TIME_ALIGNABLE="true"/>
  <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="assoc" CONSTRAINTS="Symbolic_Association" TIME_ALIGNABLE="false"/>
</ANNOTATION_DOCUMENT>
"#;

#[tokio::test]
async fn transcripts_import_as_utterances_frames_and_labels() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let path = format!("/api/v1/demonstrations/{did}/transcripts");

    let vtt = "WEBVTT\n\n00:01.000 --> 00:02.000\n<v Ben>now the left sleeve\n\n00:04.000 --> 00:05.500\nin half\n";
    let r = s.post_raw(&path, "text/vtt", vtt).await;
    assert_eq!(r.status, 200, "{}", r.text());
    let body = r.json();
    assert_eq!(
        (body["format"].as_str(), body["utterances"].as_u64()),
        (Some("vtt"), Some(2))
    );

    let r = s
        .post_raw(&format!("{path}?format=eaf"), "application/xml", EAF)
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let body = r.json();
    assert_eq!(body["utterances"], 1);
    assert_eq!(body["labels"], 1);
    assert_eq!(body["frames"], 1);
    assert_eq!(
        body["tiers"],
        serde_json::json!(["speech", "frame", "primitive"])
    );

    let items = s
        .get(&format!("/api/v1/demonstrations/{did}/utterances"))
        .await
        .json()["items"]
        .clone();
    let items = items.as_array().unwrap();
    assert_eq!(items.len(), 3);
    let imported = items.iter().find(|u| u["speaker"] == "Ana").unwrap();
    assert_eq!(imported["source"], "imported");
    assert_eq!(imported["verb_frame"]["verb"], "FOLD");
    let labels = s
        .get(&format!("/api/v1/demonstrations/{did}/labels"))
        .await
        .json();
    let label = &labels["items"][0];
    assert_eq!(
        (label["tier"].as_str(), label["start"].as_i64()),
        (Some("primitive"), Some(2000))
    );
    assert_eq!(label["source"], "imported:eaf");
}

#[tokio::test]
async fn a_malformed_transcript_names_its_line_and_imports_nothing() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let path = format!("/api/v1/demonstrations/{did}/transcripts");
    let srt = "1\n00:00:01,000 --> 00:00:02,000\nfine\n\n2\n00:00:03,000 -> 00:00:04,000\nbroken\n";
    let r = s.post_raw(&path, "text/plain", srt).await;
    assert_eq!(r.status, 400, "{}", r.text());
    let problem = r.json();
    assert_eq!(problem["line"], 6, "{problem}");
    assert!(
        problem["detail"].as_str().unwrap().contains("-->"),
        "{problem}"
    );
    let listed = s
        .get(&format!("/api/v1/demonstrations/{did}/utterances"))
        .await
        .json();
    assert_eq!(
        listed["items"].as_array().unwrap().len(),
        0,
        "nothing imported"
    );

    let unknown = s
        .post_raw(&format!("{path}?format=docx"), "text/plain", srt)
        .await;
    assert_eq!(
        (unknown.status, unknown.json()["field"].as_str()),
        (400, Some("format"))
    );
    let what = s.post_raw(&path, "text/plain", "just some notes").await;
    assert_eq!(what.status, 400);
    let missing = s
        .post_raw(
            "/api/v1/demonstrations/nope/transcripts",
            "text/plain",
            srt.replace(" -> ", " --> "),
        )
        .await;
    assert_eq!(missing.status, 404, "{}", missing.text());
    let no_tier = s
        .post_raw(&format!("{path}?tier=words"), "text/plain", EAF)
        .await;
    assert_eq!(no_tier.status, 400);
    assert!(
        no_tier.json()["detail"]
            .as_str()
            .unwrap()
            .contains("speech")
    );
}
