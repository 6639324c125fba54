# MIME: Multiple Interactions Made Easy, the robot demonstration set of NN:MIME.
name: mime
version: "2018"
description: >
  8,260 human and robot (Baxter) demonstrations of 20 manipulation tasks,
  recorded from 4 viewpoints (Sharma et al., CoRL 2018). The thesis pre-trained
  NN:MIME on it (Table 4.7, Fig 4.9).
licence: "Research use; see https://sites.google.com/view/mimedataset"
stand_in: false
urls:
  - https://sites.google.com/view/mimedataset
mirrors: []
fetch:
  kind: manual
  instructions: >
    Request/download the per-task archives from the dataset site and unpack them
    into <data>/mime/<task id>/<execution>/ (hd_kinect_rgb and the other views as
    frame folders or videos), then `o2a data verify mime --record`.
layout: "<task>/<execution>/{hd_kinect_rgb,rd_kinect_rgb,...}: 4 viewpoints per execution"
splits:
  - {name: all, count: 8260}
  - {name: tasks, count: 20}
used_by:
  - "Table 4.7 (pre-training NN:MIME)"
  - "Fig 4.9"
files: []
