# UrbanSound8K: for the sound extension of §5.3.1.
name: urbansound8k
version: "1.0"
description: >
  8,732 labelled sound excerpts (<= 4 s) of 10 urban sound classes, in 10
  predefined folds (Salamon, Jacoby and Bello, ACM MM 2014).
licence: "CC BY-NC 3.0"
stand_in: false
urls:
  - https://urbansounddataset.weebly.com/urbansound8k.html
mirrors:
  - https://zenodo.org/record/1203745
fetch:
  kind: http
  url: https://zenodo.org/record/1203745/files/UrbanSound8K.tar.gz
  instructions: >
    Download UrbanSound8K.tar.gz and unpack it into <data>/urbansound8k/ so that
    <data>/urbansound8k/UrbanSound8K/audio/fold1..fold10 and
    metadata/UrbanSound8K.csv exist, then `o2a data verify urbansound8k --record`.
layout: "UrbanSound8K/audio/fold<1-10>/<fsID>-<classID>-<occurrenceID>-<sliceID>.wav; metadata/UrbanSound8K.csv"
splits:
  - {name: all, count: 8732}
  - {name: folds, count: 10}
used_by:
  - "§5.3.1 (future work: multi-modal learning)"
files:
  - {path: UrbanSound8K.tar.gz, size: null, sha256: null}
