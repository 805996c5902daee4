# A libFuzzer corpus input replayed as a cue sequence (tests/fuzz/safety_fuzz.cpp format).
name: fuzz_corpus
description: "fuzzer corpus input engage_hostile replayed"
duration_s: 10
input: {kind: corpus, file: tests/fuzz/corpus/safety/engage_hostile}
