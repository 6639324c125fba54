# UCF101: the action-recognition set the thesis pre-trained NN:UCF101 on.
name: ucf101
version: "2012 (CRCV-TR-12-01)"
description: >
  13,320 YouTube clips of 101 human action classes (XviD AVI, 320x240, 25 fps),
  grouped into 25 groups per class. The thesis pre-trained C3D on a random
  9,990/3,330 train/test split (Table 3.3).
licence: "Research use; see https://www.crcv.ucf.edu/data/UCF101.php (no explicit licence file)"
stand_in: false
urls:
  - https://www.crcv.ucf.edu/data/UCF101/UCF101.rar
  - https://www.crcv.ucf.edu/data/UCF101/UCF101TrainTestSplits-RecognitionTask.zip
mirrors:
  - https://huggingface.co/datasets (community copies; check their checksums)
fetch:
  kind: http
  url: https://www.crcv.ucf.edu/data/UCF101/UCF101.rar
  instructions: >
    Download UCF101.rar and UCF101TrainTestSplits-RecognitionTask.zip, unpack
    them into <data>/ucf101/ so that <data>/ucf101/UCF-101/<Class>/v_<Class>_gXX_cYY.avi
    and <data>/ucf101/ucfTrainTestlist/{classInd.txt,trainlist01.txt,testlist01.txt}
    exist, then run `o2a data verify ucf101 --record` once to pin the checksums.
layout: >
  UCF-101/<Class>/v_<Class>_g<group 01-25>_c<clip>.avi; ucfTrainTestlist/classInd.txt
  maps "1 ApplyEyeMakeup" (1-based ids); trainlistNN.txt lines are
  "<Class>/<file>.avi <id>"; testlistNN.txt lines are "<Class>/<file>.avi" (no id).
  Official splits keep whole groups out of training (split 1: groups 8-25 train, 1-7 test).
splits:
  - {name: all, count: 13320}
  - {name: official-split1-train, count: 9537}
  - {name: official-split1-test, count: 3783}
  - {name: thesis-random-train, count: 9990}
  - {name: thesis-random-test, count: 3330}
used_by:
  - "Table 3.3 (pre-training NN:UCF101)"
  - "Fig 3.6, Table 3.9 (test accuracy along pre-training)"
# Checksums are not recorded: this machine cannot reach the host. `verify`
# reports them as unpinned until `--record` writes them from a download.
files:
  - {path: UCF101.rar, size: null, sha256: null}
  - {path: UCF101TrainTestSplits-RecognitionTask.zip, size: null, sha256: null}
