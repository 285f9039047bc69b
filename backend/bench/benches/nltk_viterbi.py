"""Parses sentences with NLTK's ViterbiParser, for `make bench`'s side-by-side
comparison with taskstudio's Viterbi parser.

Reads JSON from stdin: {"grammar": "<PCFG in NLTK's text format>",
"sentences": [["tok", ...], ...]}. Writes JSON to stdout: {"results":
[{"logprob": natural log of the best parse's probability or null,
"seconds": parse time[, "timeout": true when NLTK gave up]}, ...]}.
"""
import json
import math
import sys
import time

import nltk


def main():
    job = json.load(sys.stdin)
    grammar = nltk.PCFG.fromstring(job["grammar"])
    parser = nltk.ViterbiParser(grammar)
    results = []
    for tokens in job["sentences"]:
        start = time.perf_counter()
        try:
            trees = list(parser.parse(tokens))
        except TimeoutError:
            # NLTK 3.10 gives up after max_time (5 s by default).
            results.append({"logprob": None, "seconds": time.perf_counter() - start, "timeout": True})
            continue
        seconds = time.perf_counter() - start
        logprob = math.log(trees[0].prob()) if trees else None
        results.append({"logprob": logprob, "seconds": seconds})
    json.dump({"results": results}, sys.stdout)


if __name__ == "__main__":
    main()
