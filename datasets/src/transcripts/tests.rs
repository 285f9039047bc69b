//! Tests of the transcript readers: good files of each format, and
//! malformed ones rejected with the line of the fault.

use super::*;

const VTT: &str = "\u{feff}WEBVTT - cloth folding\nKind: captions\n\nNOTE written by hand\nover two lines\n\n1\n00:01.000 --> 00:02.500 align:start\n<v Ana>fold the <b>right</b> sleeve</v>\n\nSTYLE\n::cue { color: red }\n\n01:00:03.000 --> 01:00:04.000\nnow the left &amp; the\nmiddle\n";

#[test]
fn webvtt_cues_with_identifiers_voices_markup_and_hours() {
    let t = parse(VTT, None, None).unwrap();
    assert_eq!(t.format, Format::Vtt);
    let s = &t.tiers[0].segments;
    assert_eq!(s.len(), 2);
    assert_eq!((s[0].start_ms, s[0].end_ms), (1000, 2500));
    assert_eq!(s[0].text, "fold the right sleeve");
    assert_eq!(s[0].speaker, "Ana");
    assert_eq!((s[1].start_ms, s[1].end_ms), (3_603_000, 3_604_000));
    assert_eq!(s[1].text, "now the left & the middle");
}

#[test]
fn malformed_webvtt_is_rejected_with_its_line() {
    let e = parse(
        "WEBVTTX\n\n00:01.000 --> 00:02.000\nhi\n",
        Some(Format::Vtt),
        None,
    )
    .unwrap_err();
    assert_eq!(e.line, 1);
    let e = parse(
        "WEBVTT\n\n00:01.000 --> 00:02.000\nhi\n\n00:01.0 --> 00:02.000\nbad\n",
        None,
        None,
    )
    .unwrap_err();
    assert_eq!(e.line, 6, "{e}");
    assert!(e.message.contains("00:01.0"), "{e}");
    let e = parse(
        "WEBVTT\n\n\n\n00:03.000 --> 00:02.000\nbackwards\n",
        None,
        None,
    )
    .unwrap_err();
    assert_eq!(e.line, 5, "{e}");
    let e = parse("WEBVTT\n\nid-only\nno timing here\n", None, None).unwrap_err();
    assert_eq!(e.line, 4, "{e}");
    let e = parse(
        "WEBVTT\n\n00:61.000 --> 01:02.000\nsixty-one seconds\n",
        None,
        None,
    )
    .unwrap_err();
    assert_eq!(e.line, 3, "{e}");
}

#[test]
fn srt_cues_drop_markup_and_positioning() {
    let srt = "1\r\n00:00:01,000 --> 00:00:02,000\r\n<i>fold it</i>\r\nin half\r\n\r\n2\r\n00:00:03,250 --> 00:00:04,000\r\n{\\an8}done\r\n";
    let t = parse(srt, None, Some("x.srt")).unwrap();
    assert_eq!(t.format, Format::Srt);
    let s = &t.tiers[0].segments;
    assert_eq!(s.len(), 2);
    assert_eq!(
        (s[0].start_ms, s[0].end_ms, s[0].text.as_str()),
        (1000, 2000, "fold it in half")
    );
    assert_eq!((s[1].start_ms, s[1].text.as_str()), (3250, "done"));
}

#[test]
fn malformed_srt_is_rejected_with_its_line() {
    let ok = "1\n00:00:01,000 --> 00:00:02,000\na\n\n";
    let e = parse(
        &format!("{ok}two\n00:00:03,000 --> 00:00:04,000\nb\n"),
        Some(Format::Srt),
        None,
    )
    .unwrap_err();
    assert_eq!(e.line, 5, "{e}");
    let e = parse(
        &format!("{ok}2\n00:00:03.000 --> 00:00:04,000\nb\n"),
        Some(Format::Srt),
        None,
    )
    .unwrap_err();
    assert_eq!(e.line, 6, "{e}");
    let e = parse(&format!("{ok}3\n"), Some(Format::Srt), None).unwrap_err();
    assert_eq!(e.line, 5, "{e}");
}

const TEXTGRID_LONG: &str = r#"File type = "ooTextFile"
Object class = "TextGrid"

xmin = 0
xmax = 4.5
tiers? <exists>
size = 2
item []:
    item [1]:
        class = "IntervalTier"
        name = "utterances"
        xmin = 0
        xmax = 4.5
        intervals: size = 3
        intervals [1]:
            xmin = 0
            xmax = 1.25
            text = ""
        intervals [2]:
            xmin = 1.25
            xmax = 3.0005
            text = "fold the ""right"" sleeve"
        intervals [3]:
            xmin = 3.0005
            xmax = 4.5
            text = "in half"
    item [2]:
        class = "TextTier"
        name = "events"
        xmin = 0
        xmax = 4.5
        points: size = 1
        points [1]:
            number = 2
            mark = "grip"
"#;

const TEXTGRID_SHORT: &str = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n4.5\n<exists>\n2\n\"IntervalTier\"\n\"utterances\"\n0\n4.5\n3\n0\n1.25\n\"\"\n1.25\n3.0005\n\"fold the \"\"right\"\" sleeve\"\n3.0005\n4.5\n\"in half\"\n\"TextTier\"\n\"events\"\n0\n4.5\n1\n2\n\"grip\"\n";

#[test]
fn textgrid_long_and_short_formats_read_alike() {
    let long = parse(TEXTGRID_LONG, None, None).unwrap();
    let short = parse(TEXTGRID_SHORT, None, None).unwrap();
    assert_eq!(long.format, Format::TextGrid);
    assert_eq!(long, short);
    let u = &long.tiers[0];
    assert_eq!(u.name, "utterances");
    assert_eq!(u.segments.len(), 2, "the empty interval is dropped");
    assert_eq!((u.segments[0].start_ms, u.segments[0].end_ms), (1250, 3001));
    assert_eq!(u.segments[0].text, "fold the \"right\" sleeve");
    let p = &long.tiers[1].segments[0];
    assert_eq!(
        (p.start_ms, p.end_ms, p.text.as_str()),
        (2000, 2000, "grip")
    );
}

#[test]
fn textgrid_in_utf16_is_decoded() {
    let mut bytes = vec![0xFF, 0xFE];
    for unit in TEXTGRID_SHORT.encode_utf16() {
        bytes.extend(unit.to_le_bytes());
    }
    let text = decode_text(&bytes).unwrap();
    assert_eq!(parse(&text, None, None).unwrap().tiers.len(), 2);
    assert_eq!(decode_text(b"ok\n\xff").unwrap_err().line, 2);
}

#[test]
fn malformed_textgrids_are_rejected_with_their_line() {
    let broken = TEXTGRID_LONG.replace("xmax = 1.25", "xmax = 1.2.5");
    assert_eq!(parse(&broken, None, None).unwrap_err().line, 17);
    let unclosed = TEXTGRID_LONG.replace("\"in half\"", "\"in half");
    let e = parse(&unclosed, None, None).unwrap_err();
    assert_eq!(e.line, 26, "{e}");
    assert!(e.message.contains("closing quote"), "{e}");
    let class = TEXTGRID_LONG.replace("\"TextTier\"", "\"PitchTier\"");
    assert_eq!(parse(&class, None, None).unwrap_err().line, 28);
    let truncated: String = TEXTGRID_LONG
        .lines()
        .take(22)
        .collect::<Vec<_>>()
        .join("\n");
    let e = parse(&truncated, None, None).unwrap_err();
    assert!(e.message.contains("ends"), "{e}");
    let backwards = TEXTGRID_SHORT.replace("3.0005\n4.5\n\"in", "3.0005\n2.5\n\"in");
    assert!(
        parse(&backwards, None, None)
            .unwrap_err()
            .message
            .contains("before")
    );
}

const EAF: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT AUTHOR="" DATE="2026-12-13T00:00:00+00:00" FORMAT="3.0" VERSION="3.0">
    <HEADER MEDIA_FILE="" TIME_UNITS="milliseconds">
        <MEDIA_DESCRIPTOR MEDIA_URL="file:///demo.webm" MIME_TYPE="video/webm"/>
    </HEADER>
    <TIME_ORDER>
        <TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="1000"/>
        <TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="2000"/>
        <TIME_SLOT TIME_SLOT_ID="ts3"/>
        <TIME_SLOT TIME_SLOT_ID="ts4" TIME_VALUE="4000"/>
    </TIME_ORDER>
    <TIER LINGUISTIC_TYPE_REF="utterance" PARTICIPANT="Ben" TIER_ID="speech">
        <ANNOTATION>
            <ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
                <ANNOTATION_VALUE>fold the right sleeve</ANNOTATION_VALUE>
            </ALIGNABLE_ANNOTATION>
        </ANNOTATION>
        <ANNOTATION>
            <ALIGNABLE_ANNOTATION ANNOTATION_ID="a2" TIME_SLOT_REF1="ts3" TIME_SLOT_REF2="ts4">
                <ANNOTATION_VALUE>now in half</ANNOTATION_VALUE>
            </ALIGNABLE_ANNOTATION>
        </ANNOTATION>
    </TIER>
    <TIER LINGUISTIC_TYPE_REF="frame" PARENT_REF="speech" TIER_ID="verb frames">
        <ANNOTATION>
            <REF_ANNOTATION ANNOTATION_ID="a3" ANNOTATION_REF="a1">
                <ANNOTATION_VALUE>FOLD [PART: right sleeve]</ANNOTATION_VALUE>
            </REF_ANNOTATION>
        </ANNOTATION>
    </TIER>
    <TIER LINGUISTIC_TYPE_REF="words" PARENT_REF="speech" TIER_ID="words">
        <ANNOTATION>
            <REF_ANNOTATION ANNOTATION_ID="w2" ANNOTATION_REF="a2" PREVIOUS_ANNOTATION="w1">
                <ANNOTATION_VALUE>half</ANNOTATION_VALUE>
            </REF_ANNOTATION>
        </ANNOTATION>
        <ANNOTATION>
            <REF_ANNOTATION ANNOTATION_ID="w1" ANNOTATION_REF="a2">
                <ANNOTATION_VALUE>now-in</ANNOTATION_VALUE>
            </REF_ANNOTATION>
        </ANNOTATION>
    </TIER>
    <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="utterance" TIME_ALIGNABLE="true"/>
    <LINGUISTIC_TYPE CONSTRAINTS="Symbolic_Association" LINGUISTIC_TYPE_ID="frame" TIME_ALIGNABLE="false"/>
    <LINGUISTIC_TYPE CONSTRAINTS="Symbolic_Subdivision" LINGUISTIC_TYPE_ID="words" TIME_ALIGNABLE="false"/>
</ANNOTATION_DOCUMENT>
"#;

#[test]
fn elan_tiers_slots_references_and_subdivisions() {
    let t = parse(EAF, None, Some("demo.eaf")).unwrap();
    assert_eq!(t.format, Format::Eaf);
    let names: Vec<&str> = t.tiers.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["speech", "verb frames", "words"]);
    let speech = &t.tiers[0].segments;
    assert_eq!(speech[0].speaker, "Ben");
    // ts3 has no value: halfway between ts2 (2000) and ts4 (4000).
    assert_eq!((speech[1].start_ms, speech[1].end_ms), (3000, 4000));
    let frames = &t.tiers[1];
    assert_eq!(frames.parent.as_deref(), Some("speech"));
    assert_eq!(frames.constraint.as_deref(), Some("Symbolic_Association"));
    assert_eq!(
        (frames.segments[0].start_ms, frames.segments[0].end_ms),
        (1000, 2000)
    );
    // The subdivision shares a2's interval in PREVIOUS_ANNOTATION order.
    let words: Vec<(i64, i64, &str)> = t.tiers[2]
        .segments
        .iter()
        .map(|s| (s.start_ms, s.end_ms, s.text.as_str()))
        .collect();
    assert_eq!(words, [(3000, 3500, "now-in"), (3500, 4000, "half")]);

    let split = t.split(None).unwrap();
    assert_eq!(split.utterances.unwrap().name, "speech");
    assert_eq!(split.frames.unwrap().name, "verb frames");
    assert_eq!(split.labels.len(), 1);
    assert_eq!(split.labels[0].name, "words");
    assert!(t.split(Some("nope")).unwrap_err().contains("speech"));
}

#[test]
fn malformed_elan_files_are_rejected_with_their_line() {
    let unclosed = EAF.replace(
        "</TIER>\n    <TIER LINGUISTIC_TYPE_REF=\"frame\"",
        "\n    <TIER LINGUISTIC_TYPE_REF=\"frame\"",
    );
    let e = parse(&unclosed, Some(Format::Eaf), None).unwrap_err();
    assert!(e.column.is_some() && e.message.contains("XML"), "{e}");
    let dangling = EAF.replace("TIME_SLOT_REF2=\"ts2\"", "TIME_SLOT_REF2=\"ts9\"");
    let e = parse(&dangling, None, None).unwrap_err();
    assert_eq!(e.line, 14, "{e}");
    assert!(e.message.contains("ts9"), "{e}");
    let orphan = EAF.replace("ANNOTATION_REF=\"a1\"", "ANNOTATION_REF=\"a7\"");
    assert_eq!(parse(&orphan, None, None).unwrap_err().line, 26);
    let value = EAF.replace("TIME_VALUE=\"4000\"", "TIME_VALUE=\"4s\"");
    assert_eq!(parse(&value, None, None).unwrap_err().line, 10);
    let units = EAF.replace("TIME_UNITS=\"milliseconds\"", "TIME_UNITS=\"NTSC-frames\"");
    assert_eq!(parse(&units, None, None).unwrap_err().line, 3);
}

#[test]
fn formats_are_told_apart_by_content_then_extension() {
    assert_eq!(Format::detect(VTT, None), Some(Format::Vtt));
    assert_eq!(Format::detect(TEXTGRID_SHORT, None), Some(Format::TextGrid));
    assert_eq!(Format::detect(EAF, None), Some(Format::Eaf));
    assert_eq!(
        Format::detect("1\n00:00:01,000 --> 00:00:02,000\nx\n", None),
        Some(Format::Srt)
    );
    assert_eq!(
        Format::detect("", Some("a.TextGrid")),
        Some(Format::TextGrid)
    );
    assert_eq!(Format::detect("hello", Some("notes.txt")), None);
    assert!(
        parse("hello", None, None)
            .unwrap_err()
            .message
            .contains("format")
    );
    assert!(Format::from_name("docx").is_err());
}

#[test]
fn hostile_and_inconsistent_elan_files_are_refused() {
    // A DTD of any kind: no entity is expanded and nothing outside is read.
    let external = EAF.replacen(
        "<ANNOTATION_DOCUMENT",
        "<!DOCTYPE ANNOTATION_DOCUMENT [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>\n<ANNOTATION_DOCUMENT",
        1,
    )
    .replace("fold the right sleeve", "&x;");
    let e = parse(&external, Some(Format::Eaf), None).unwrap_err();
    assert!(e.message.contains("XML"), "{e}");
    let laughs = format!(
        "<?xml version=\"1.0\"?>\n<!DOCTYPE ANNOTATION_DOCUMENT [<!ENTITY a \"lol\">{}]>\n<ANNOTATION_DOCUMENT>&j;</ANNOTATION_DOCUMENT>",
        (b'b'..=b'j')
            .map(|c| format!(
                "<!ENTITY {} \"{}\">",
                c as char,
                format!("&{};", (c - 1) as char).repeat(10)
            ))
            .collect::<String>()
    );
    let started = std::time::Instant::now();
    assert!(parse(&laughs, Some(Format::Eaf), None).is_err());
    assert!(started.elapsed().as_secs() < 2, "no expansion");

    let out_of_order = EAF.replace("TIME_VALUE=\"4000\"", "TIME_VALUE=\"100\"");
    let e = parse(&out_of_order, None, None).unwrap_err();
    assert!(e.message.contains("out of order"), "{e}");
    let no_parent = EAF.replace(
        "PARENT_REF=\"speech\" TIER_ID=\"verb frames\"",
        "PARENT_REF=\"talk\" TIER_ID=\"verb frames\"",
    );
    let e = parse(&no_parent, None, None).unwrap_err();
    assert!(e.message.contains("\"talk\""), "{e}");
    let no_type = EAF.replace(
        "LINGUISTIC_TYPE_REF=\"words\"",
        "LINGUISTIC_TYPE_REF=\"syllables\"",
    );
    let e = parse(&no_type, None, None).unwrap_err();
    assert!(e.message.contains("syllables"), "{e}");
}

#[test]
fn enormous_counts_in_a_textgrid_header_are_not_believed() {
    let huge = TEXTGRID_LONG.replacen("intervals: size = 3", "intervals: size = 99999999999999", 1);
    let started = std::time::Instant::now();
    let e = parse(&huge, Some(Format::TextGrid), None).unwrap_err();
    assert!(started.elapsed().as_secs() < 2, "{e}");
    let tiers = TEXTGRID_LONG.replacen("size = 2", "size = 18446744073709551615", 1);
    assert!(parse(&tiers, Some(Format::TextGrid), None).is_err());
}

/// An EAF whose body nests `depth` `<a>` elements inside the root.
fn nested_eaf(depth: usize) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<ANNOTATION_DOCUMENT>\n{}{}\n</ANNOTATION_DOCUMENT>\n",
        "<a>".repeat(depth),
        "</a>".repeat(depth)
    )
}

#[test]
fn deeply_nested_xml_is_refused_before_it_is_parsed() {
    // 200,000 levels overflowed the stack inside roxmltree and took the
    // whole process down.
    let started = std::time::Instant::now();
    let e = parse(&nested_eaf(200_000), Some(Format::Eaf), None).unwrap_err();
    assert!(started.elapsed().as_secs() < 5, "{e}");
    assert!(e.message.contains("nested"), "{e}");
    // The root is level 1 (line 2); the first <a> too deep is level 65.
    let first_too_deep = xml_depth::MAX_XML_DEPTH;
    assert_eq!((e.line, e.column), (3, Some(3 * (first_too_deep - 1) + 1)));
    // At the limit the document is read (it has no tiers).
    let at_limit = nested_eaf(xml_depth::MAX_XML_DEPTH - 1);
    assert!(
        parse(&at_limit, Some(Format::Eaf), None)
            .unwrap()
            .tiers
            .is_empty()
    );
}

#[test]
fn the_depth_pre_pass_skips_what_is_not_an_element() {
    let depth = |text: &str| xml_depth::max_depth(text, 100).unwrap();
    assert_eq!(depth(""), 0);
    assert_eq!(depth("<a/>"), 1);
    assert_eq!(depth("<a><b/><b></b></a>"), 2);
    assert_eq!(depth("<a>\n<b x=\"/>\" y='>'><c/></b></a>"), 3);
    assert_eq!(depth("<a><!-- <b><c><d> --></a>"), 1);
    assert_eq!(depth("<a><![CDATA[<b><c>]]></a>"), 1);
    assert_eq!(depth("<?xml version=\"1.0\"?><?pi <b><c> ?><a/>"), 1);
    assert_eq!(
        depth("<!DOCTYPE a [<!ENTITY x \"<b>\"> <!-- ' --> <!ELEMENT a ANY>]><a><b/></a>"),
        2
    );
    assert_eq!(depth("<a><b></b><b><c/></b></a>"), 3);
    // Unterminated constructs end the scan; roxmltree reports them.
    assert_eq!(depth("<a><b><!-- <c><d><e>"), 2);
    assert_eq!(depth("<a><b x=\"<c><d>"), 2);
    let e = xml_depth::max_depth("<a>\n  <b><c/></b></a>", 2).unwrap_err();
    assert_eq!((e.line, e.column), (2, Some(6)));
    assert!(e.message.contains("at most 2"), "{e}");
    // Columns count characters, not bytes.
    let e = xml_depth::max_depth("<é><b><c/></b></é>", 2).unwrap_err();
    assert_eq!((e.line, e.column), (1, Some(7)));
}

/// An ELAN file of `n` utterances whose every other time slot has no value,
/// a tier of `n` references each naming the one before as its parent, and
/// `words` subdivisions of the first utterance listed last to first.
fn large_eaf(n: usize, words: usize) -> String {
    let mut slots = String::new();
    let mut speech = String::new();
    let mut chain = String::new();
    for i in 0..n {
        slots += &format!(
            "        <TIME_SLOT TIME_SLOT_ID=\"ts{}\" TIME_VALUE=\"{}\"/>\n        <TIME_SLOT TIME_SLOT_ID=\"ts{}\"/>\n",
            2 * i,
            1000 * i,
            2 * i + 1
        );
        speech += &format!(
            "        <ANNOTATION>\n            <ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a{i}\" TIME_SLOT_REF1=\"ts{}\" TIME_SLOT_REF2=\"ts{}\">\n                <ANNOTATION_VALUE>utterance {i}</ANNOTATION_VALUE>\n            </ALIGNABLE_ANNOTATION>\n        </ANNOTATION>\n",
            2 * i,
            2 * i + 1
        );
        let parent = if i == 0 {
            "a0".to_string()
        } else {
            format!("r{}", i - 1)
        };
        chain += &format!(
            "        <ANNOTATION>\n            <REF_ANNOTATION ANNOTATION_ID=\"r{i}\" ANNOTATION_REF=\"{parent}\">\n                <ANNOTATION_VALUE>note {i}</ANNOTATION_VALUE>\n            </REF_ANNOTATION>\n        </ANNOTATION>\n"
        );
    }
    let mut parts = String::new();
    for i in (0..words).rev() {
        let previous = match i {
            0 => String::new(),
            _ => format!(" PREVIOUS_ANNOTATION=\"w{}\"", i - 1),
        };
        parts += &format!(
            "        <ANNOTATION>\n            <REF_ANNOTATION ANNOTATION_ID=\"w{i}\" ANNOTATION_REF=\"a1\"{previous}>\n                <ANNOTATION_VALUE>w{i}</ANNOTATION_VALUE>\n            </REF_ANNOTATION>\n        </ANNOTATION>\n"
        );
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ANNOTATION_DOCUMENT FORMAT=\"3.0\" VERSION=\"3.0\">\n    <HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\"/>\n    <TIME_ORDER>\n{slots}    </TIME_ORDER>\n    <TIER LINGUISTIC_TYPE_REF=\"utterance\" TIER_ID=\"speech\">\n{speech}    </TIER>\n    <TIER LINGUISTIC_TYPE_REF=\"note\" PARENT_REF=\"speech\" TIER_ID=\"notes\">\n{chain}    </TIER>\n    <TIER LINGUISTIC_TYPE_REF=\"words\" PARENT_REF=\"speech\" TIER_ID=\"words\">\n{parts}    </TIER>\n    <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID=\"utterance\" TIME_ALIGNABLE=\"true\"/>\n    <LINGUISTIC_TYPE CONSTRAINTS=\"Symbolic_Association\" LINGUISTIC_TYPE_ID=\"note\" TIME_ALIGNABLE=\"false\"/>\n    <LINGUISTIC_TYPE CONSTRAINTS=\"Symbolic_Subdivision\" LINGUISTIC_TYPE_ID=\"words\" TIME_ALIGNABLE=\"false\"/>\n</ANNOTATION_DOCUMENT>\n"
    )
}

#[test]
fn a_large_elan_file_is_read_in_linear_time() {
    // Lines were found by rescanning the text, slots interpolated by
    // scanning every slot, references resolved a generation per pass over
    // all of them: 1.7 MB took 40 s of a worker.
    let (n, words) = (3_000, 1_000);
    let text = large_eaf(n, words);
    assert!(text.len() > 1_600_000, "{} bytes", text.len());
    let started = std::time::Instant::now();
    let t = parse(&text, Some(Format::Eaf), None).unwrap();
    let took = started.elapsed();
    assert!(took.as_secs_f64() < 5.0, "took {took:?}");
    let speech = &t.tiers[0].segments;
    assert_eq!(speech.len(), n);
    assert_eq!((speech[7].start_ms, speech[7].end_ms), (7000, 7500));
    // The last slot has no valued slot after it: it takes the one before.
    let last = 1000 * (n as i64 - 1);
    assert_eq!((speech[n - 1].start_ms, speech[n - 1].end_ms), (last, last));
    let notes = &t.tiers[1].segments;
    assert_eq!(notes.len(), n);
    assert!(notes.iter().all(|s| (s.start_ms, s.end_ms) == (0, 500)));
    // a1 (1000–1500 ms) shared out in chain order, not file order.
    let parts = &t.tiers[2].segments;
    assert_eq!(parts.len(), words);
    assert_eq!(parts[0].text, "w0");
    assert_eq!(parts[words - 1].text, format!("w{}", words - 1));
    assert_eq!((parts[0].start_ms, parts[words - 1].end_ms), (1000, 1500));
    // An error found late in a large file still has its line.
    let last_ref = "TIME_SLOT_REF2=\"ts5999\"";
    let broken = text.replacen(last_ref, "TIME_SLOT_REF2=\"ts99999\"", 1);
    let e = parse(&broken, Some(Format::Eaf), None).unwrap_err();
    let line = 1 + text[..text.find(last_ref).unwrap()].matches('\n').count();
    assert_eq!(e.line, line, "{e}");
}

#[test]
fn times_out_of_range_are_errors_that_name_the_line() {
    // 99999999999 h is 3.6e17 ms, past MAX_TIME_MS; 10^15 h overflowed
    // an i64 (a panic in debug builds, a wrapped time in release).
    let huge = "9".repeat(45);
    for hours in ["99999999999", "999999999999999", huge.as_str()] {
        let srt = format!(
            "1\n00:00:01,000 --> 00:00:02,000\na\n\n2\n{hours}:00:00,000 --> {hours}:00:01,000\nb\n"
        );
        let e = parse(&srt, Some(Format::Srt), None).unwrap_err();
        assert_eq!(e.line, 6, "{e}");
        assert!(e.message.contains("out of range"), "{e}");
        let vtt = format!("WEBVTT\n\n{hours}:00:00.000 --> {hours}:00:01.000\nb\n");
        let e = parse(&vtt, Some(Format::Vtt), None).unwrap_err();
        assert_eq!(e.line, 3, "{e}");
        assert!(e.message.contains("out of range"), "{e}");
    }
    let h = MAX_TIME_MS / 3_600_000;
    let latest = format!("1\n{h}:00:00,000 --> {h}:00:01,000\nlate\n");
    let s = &parse(&latest, Some(Format::Srt), None).unwrap().tiers[0].segments[0];
    assert_eq!(s.end_ms, h * 3_600_000 + 1000);

    let value = EAF.replace("TIME_VALUE=\"4000\"", "TIME_VALUE=\"9223372036854775807\"");
    let e = parse(&value, None, None).unwrap_err();
    assert_eq!(e.line, 10, "{e}");
    assert!(e.message.contains("out of range"), "{e}");
    // The longest interval cut into many parts: (end - start) * i
    // overflowed an i64.
    let parts: String = (0..3000)
        .map(|i| format!("<ANNOTATION><REF_ANNOTATION ANNOTATION_ID=\"p{i}\" ANNOTATION_REF=\"a2\"><ANNOTATION_VALUE>p</ANNOTATION_VALUE></REF_ANNOTATION></ANNOTATION>\n"))
        .collect();
    let wide = EAF
        .replace("TIME_VALUE=\"1000\"", "TIME_VALUE=\"0\"")
        .replace("TIME_VALUE=\"4000\"", &format!("TIME_VALUE=\"{MAX_TIME_MS}\""))
        .replace(
            "<TIER LINGUISTIC_TYPE_REF=\"words\" PARENT_REF=\"speech\" TIER_ID=\"words\">\n",
            &format!(
                "<TIER LINGUISTIC_TYPE_REF=\"words\" PARENT_REF=\"speech\" TIER_ID=\"words\">\n{parts}"
            ),
        );
    let t = parse(&wide, None, None).unwrap();
    let words = &t.tiers[2].segments;
    assert_eq!(words.len(), 3002);
    assert!(words.windows(2).all(|w| w[0].end_ms <= w[1].start_ms));
    assert_eq!(words.last().unwrap().end_ms, MAX_TIME_MS);

    let far = TEXTGRID_SHORT.replace("3.0005\n4.5\n\"in half\"", "3.0005\n1e300\n\"in half\"");
    let e = parse(&far, None, None).unwrap_err();
    assert_eq!(e.line, 19, "{e}");
    assert!(e.message.contains("out of range"), "{e}");
}

#[test]
fn oversize_transcripts_are_refused_before_they_are_read() {
    let big = vec![b'\n'; MAX_TRANSCRIPT_BYTES + 1];
    let e = decode_text(&big).unwrap_err();
    assert!(e.message.contains("at most"), "{e}");
    let text = format!("WEBVTT\n{}", " ".repeat(MAX_TRANSCRIPT_BYTES));
    let e = parse(&text, None, None).unwrap_err();
    assert_eq!(e.line, 1);
    assert!(e.message.contains("at most"), "{e}");
    // Under the size bound, an ELAN file may still not have more nodes
    // than eaf::MAX_XML_NODES.
    let crowded = format!(
        "<ANNOTATION_DOCUMENT>{}</ANNOTATION_DOCUMENT>",
        "<a/>".repeat(eaf::MAX_XML_NODES as usize)
    );
    let e = parse(&crowded, Some(Format::Eaf), None).unwrap_err();
    assert!(e.message.contains("nodes"), "{e}");
}
