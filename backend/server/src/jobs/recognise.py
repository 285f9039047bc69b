# Recognises the words in each speech region of a 16 kHz mono WAV with
# PocketSphinx (its bundled en-us model), for taskstudio's recognise-speech job.
# Arguments: WAV, regions JSON ([[start_ms, end_ms], ...]), vocabulary file
# (one word per line; empty = PocketSphinx's general language model).
# Prints one JSON object per line per region, in order, as it is done:
# {"start_ms", "end_ms", "words": [{"word", "start_ms", "end_ms", "prob"}]}.
import json
import re
import sys
import wave

from pocketsphinx import Decoder


def main():
    wav_path, regions_path, vocabulary_path = sys.argv[1:4]
    with wave.open(wav_path, "rb") as w:
        rate = w.getframerate()
        audio = w.readframes(w.getnframes())
    regions = json.load(open(regions_path))
    words = [w.strip().lower() for w in open(vocabulary_path) if w.strip()]
    decoder = Decoder(samprate=rate, loglevel="FATAL")
    known = sorted({w for w in words if re.fullmatch(r"[a-z']+", w) and decoder.lookup_word(w)})
    if known:
        grammar = vocabulary_path + ".jsgf"
        with open(grammar, "w") as g:
            g.write("#JSGF V1.0;\ngrammar words;\npublic <utterance> = ( %s )+ ;\n" % " | ".join(known))
        decoder = Decoder(samprate=rate, loglevel="FATAL", jsgf=grammar)
    frame_ms = 10  # PocketSphinx reports times in frames of 10 ms
    for start_ms, end_ms in regions:
        lo, hi = int(start_ms * rate / 1000) * 2, int(end_ms * rate / 1000) * 2
        decoder.start_utt()
        decoder.process_raw(audio[lo:hi], full_utt=True)
        decoder.end_utt()
        found = []
        for seg in decoder.seg():
            word = re.sub(r"\(\d+\)$", "", seg.word)
            if word.startswith("<") or word.startswith("[") or word == "<sil>":
                continue
            found.append({
                "word": word,
                "start_ms": start_ms + seg.start_frame * frame_ms,
                "end_ms": start_ms + (seg.end_frame + 1) * frame_ms,
                "prob": seg.prob,
            })
        print(json.dumps({"start_ms": start_ms, "end_ms": end_ms, "words": found}), flush=True)


if __name__ == "__main__":
    main()
