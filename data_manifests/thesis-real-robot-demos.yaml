# Real single demonstrations of the thesis's real-robot tasks (§4.4).
name: thesis-real-robot-demos
version: "46faded2659fdafb8881244c7a311c092c6032de"
description: >
  Third-person demonstrations of pushing (hand-held gripper tool or the bare
  hand), hammering, sweeping and striking on a white table seen from above,
  two layouts each, stored as numbered 112x112 RGB PNG frames, one folder
  per video.
licence: as the repository leopauly/Observation-learning-Real-world
stand_in: false
urls:
  - https://github.com/leopauly/Observation-learning-Real-world
mirrors: []
fetch:
  kind: git
  url: https://github.com/leopauly/Observation-learning-Real-world
  commit: 46faded2659fdafb8881244c7a311c092c6032de
  paths:
    - S2l/ECCV/Exp2_push3dof/Demos
    - S2l/ECCV/Exp3_hammer/Demos
    - S2l/ECCV/Exp4_sweeping/Demos
    - S2l/ECCV/Exp5_striking/Demos
  instructions: >
    Clone the repository at the commit and copy Demo_real_push_{v1,v1_human,v2/0deg,v2/rotated_demo}
    to <data>/thesis-real-robot-demos/push/{v1,v1_human,v2_0deg,v2_rotated_demo}/,
    hammer_v{1,2} to hammer/, sweep_v{1,2} to sweep/ and hitting_v{1,2} to strike/v{1,2}/,
    as numbered PNG frames, where <data> is $O2A_DATA, data/ or ../shared/data.
layout: "<task>/<video>/<NNN>.png, task in {push, hammer, sweep, strike}"
splits:
  - {name: push, count: 4}
  - {name: hammer, count: 2}
  - {name: sweep, count: 2}
  - {name: strike, count: 2}
used_by:
  - "§4.4 in simulation (experiments/real_<task>_<shift>.yaml): the one demonstration STO learns from"
# sha256 and size of every frame as distributed beside this project
# (../shared/data/thesis-real-robot-demos), recorded by scripts/record_manifest_files.py.
files:
  - {path: hammer/hammer_v1/000.png, size: 16269, sha256: 03166f20fdad579716696973a245786b8da18b30baa57129bb8538bcf2ca4546}
  - {path: hammer/hammer_v1/001.png, size: 16269, sha256: 03166f20fdad579716696973a245786b8da18b30baa57129bb8538bcf2ca4546}
  - {path: hammer/hammer_v1/002.png, size: 16838, sha256: 3e40fea1c708fa0c9cf63181aa1b247ebdc5ec968d71db600f15ef1b5e2589bf}
  - {path: hammer/hammer_v1/003.png, size: 16838, sha256: 3e40fea1c708fa0c9cf63181aa1b247ebdc5ec968d71db600f15ef1b5e2589bf}
  - {path: hammer/hammer_v1/004.png, size: 16815, sha256: 7249aaae65b862d2da143d4055d2a4fa8f5d295fa8b2e024f33c6f45a573a5b0}
  - {path: hammer/hammer_v1/005.png, size: 16815, sha256: 7249aaae65b862d2da143d4055d2a4fa8f5d295fa8b2e024f33c6f45a573a5b0}
  - {path: hammer/hammer_v1/006.png, size: 16554, sha256: 0ea205675ca513d2eee7f3d02baf68a4714e0da2a0dea1407f4c2af45e44427e}
  - {path: hammer/hammer_v1/007.png, size: 16554, sha256: 0ea205675ca513d2eee7f3d02baf68a4714e0da2a0dea1407f4c2af45e44427e}
  - {path: hammer/hammer_v1/008.png, size: 17223, sha256: 45135b85f59e7dd53ec9cb51469639bfa7fd9a6c5e463ee5beca0ef9ee02c21e}
  - {path: hammer/hammer_v1/009.png, size: 17223, sha256: 45135b85f59e7dd53ec9cb51469639bfa7fd9a6c5e463ee5beca0ef9ee02c21e}
  - {path: hammer/hammer_v1/010.png, size: 17223, sha256: 45135b85f59e7dd53ec9cb51469639bfa7fd9a6c5e463ee5beca0ef9ee02c21e}
  - {path: hammer/hammer_v1/011.png, size: 17151, sha256: be1d94e972c5f5c1aceb2f8a50631f455f27ccb97c9c6b34191bd5c7b32647a9}
  - {path: hammer/hammer_v1/012.png, size: 17223, sha256: 45135b85f59e7dd53ec9cb51469639bfa7fd9a6c5e463ee5beca0ef9ee02c21e}
  - {path: hammer/hammer_v1/013.png, size: 17182, sha256: 57ebd31dc51cb1e20ac5eb5c2b0ab6c340df1f3febfb97568ec9ecfef4be95c0}
  - {path: hammer/hammer_v1/014.png, size: 17151, sha256: be1d94e972c5f5c1aceb2f8a50631f455f27ccb97c9c6b34191bd5c7b32647a9}
  - {path: hammer/hammer_v1/015.png, size: 17182, sha256: 57ebd31dc51cb1e20ac5eb5c2b0ab6c340df1f3febfb97568ec9ecfef4be95c0}
  - {path: hammer/hammer_v2/000.png, size: 16042, sha256: 6b50b96aa2a4ed59cb2c3a82e996ac45f22ddd880c1a8e5e9176cc3c3a1157a1}
  - {path: hammer/hammer_v2/001.png, size: 16042, sha256: 6b50b96aa2a4ed59cb2c3a82e996ac45f22ddd880c1a8e5e9176cc3c3a1157a1}
  - {path: hammer/hammer_v2/002.png, size: 16045, sha256: 7eec55daad6420b31d39570110d29c59af3290afa87a286cacd70b2aab8ae672}
  - {path: hammer/hammer_v2/003.png, size: 16084, sha256: 124e61e0460f316a91f8963cf9a1991449c64316850d40794ac18d83af53f4cd}
  - {path: hammer/hammer_v2/004.png, size: 16101, sha256: 6f4f58b7bda73a3c642172da22e241781fd23f19f09360d10e0eb4c66e662fa9}
  - {path: hammer/hammer_v2/005.png, size: 16101, sha256: 6f4f58b7bda73a3c642172da22e241781fd23f19f09360d10e0eb4c66e662fa9}
  - {path: hammer/hammer_v2/006.png, size: 16215, sha256: 11422c1d583f0797b0d2dfec57971e0aec3638097d3abc4ff8ef1bf9a9f87305}
  - {path: hammer/hammer_v2/007.png, size: 16215, sha256: 11422c1d583f0797b0d2dfec57971e0aec3638097d3abc4ff8ef1bf9a9f87305}
  - {path: hammer/hammer_v2/008.png, size: 17145, sha256: 958b214ddef636e1da73064c7526bf1ba15cdde0078b7fa5075d0eaf9f17f8ec}
  - {path: hammer/hammer_v2/009.png, size: 17145, sha256: 958b214ddef636e1da73064c7526bf1ba15cdde0078b7fa5075d0eaf9f17f8ec}
  - {path: hammer/hammer_v2/010.png, size: 17145, sha256: 958b214ddef636e1da73064c7526bf1ba15cdde0078b7fa5075d0eaf9f17f8ec}
  - {path: hammer/hammer_v2/011.png, size: 17162, sha256: c611d0e39c55a14a9f00420c60f65637c0d768cf133206e5974dbd97cc2b539a}
  - {path: hammer/hammer_v2/012.png, size: 17145, sha256: 958b214ddef636e1da73064c7526bf1ba15cdde0078b7fa5075d0eaf9f17f8ec}
  - {path: hammer/hammer_v2/013.png, size: 17186, sha256: c20e874cd440fae363c3824e10547a76fc5371dba753ecd4d1c58142fad0a85d}
  - {path: hammer/hammer_v2/014.png, size: 17162, sha256: c611d0e39c55a14a9f00420c60f65637c0d768cf133206e5974dbd97cc2b539a}
  - {path: hammer/hammer_v2/015.png, size: 17186, sha256: c20e874cd440fae363c3824e10547a76fc5371dba753ecd4d1c58142fad0a85d}
  - {path: push/v1/000.png, size: 17427, sha256: 67860bb5457fa2edfa25f76552e499facb48350261afbff1e4416e8a0e177059}
  - {path: push/v1/001.png, size: 17291, sha256: 9b68945324e34ce0d8334735980932229cf65e012dce5b22008ba666f442bcc2}
  - {path: push/v1/002.png, size: 17381, sha256: f4d688c7f3c9fb4e38b974c251355e67ffa48a34807e6d119e1db8e43a6e35b9}
  - {path: push/v1/003.png, size: 17359, sha256: 9432472e7671f4ed37d8efd37811cfebe35c483974c1cf7a4e6e4bea1fb5745f}
  - {path: push/v1/004.png, size: 17399, sha256: 22138eab889292d99f5befc89c6bea7bdcdce6dbb96edb43047b329102cfef6b}
  - {path: push/v1/005.png, size: 17461, sha256: a0419c2d669e148e0399cffd02763b44ac1468f0f8cb0f54184629faf80fb303}
  - {path: push/v1/006.png, size: 17752, sha256: 2b836e3b68552eab034cc867815d3a31025d782477c1ed2c79323ed3e07c544d}
  - {path: push/v1/007.png, size: 18036, sha256: f49e6e0c2d651a01432cc7575db3ea32bca7fdfe2b882cbb801fa96752d3408c}
  - {path: push/v1/008.png, size: 18433, sha256: ea83f849ef44ec1f61fa4ddce797d6a4f2b7bbf764d8153c5540e76cbf004053}
  - {path: push/v1/009.png, size: 18538, sha256: 5bfd88be2ff2d6fc5f13005a8228a5517bc2e2a37b26c7a03fa176e14cde67df}
  - {path: push/v1/010.png, size: 18640, sha256: e28bd7a8da8928d5ac41e740554831fb46ddd91d6e444fbf201d7b3814456e85}
  - {path: push/v1/011.png, size: 18604, sha256: 186441eae175121ca5080cd0b164f9694bfcbae492829ea04ec84815ae913144}
  - {path: push/v1/012.png, size: 18751, sha256: eb08d02c1ae86c37201b4b8235d0bbed4df13eb6b13f6da9313e9cf5179aa040}
  - {path: push/v1/013.png, size: 18783, sha256: df17186cee6a5804edfe44b6d419bf90680656cb460c4e539e12a147f8a36788}
  - {path: push/v1/014.png, size: 18791, sha256: 0a95421b7151084ef70ab0d520f17268a9b5a2d777bbe7b91ff435ccc2c61840}
  - {path: push/v1/015.png, size: 18784, sha256: 77c2589cef5de82d974fae2cc3d31d96c7ca2e47545bfbc91e0d00908db877a6}
  - {path: push/v1/016.png, size: 18751, sha256: 83311d5fa18cff77c93981f905df6f9e4bd797856f27fca698a0e01e03b99c6b}
  - {path: push/v1/017.png, size: 18857, sha256: c17edb69af4f2f7713295b00601c7919eb0575821756c379c6c4556925ff1bd0}
  - {path: push/v1/018.png, size: 18835, sha256: 96f010b87af968346a64daf9ad430a73032d34d81217914e7fc9f81cda0c010d}
  - {path: push/v1/019.png, size: 18979, sha256: 819a32ccb744d455ec2e0a07f7d13fdde490f3975e448b0b9e57b8b639e89a72}
  - {path: push/v1/020.png, size: 18921, sha256: d77aaa3c473db891147e2b56cfe3139d4bdff5423b3e34088fc1ea83a63b6379}
  - {path: push/v1/021.png, size: 18934, sha256: 714feda50b85aa405628c9f0d8b1c436ca7a72c0d9c520444711bd4ec933d407}
  - {path: push/v1/022.png, size: 19011, sha256: b1af613b58905155bf70d60da0cde1990d58157c16edd5c75093d0941d46e93b}
  - {path: push/v1/023.png, size: 19060, sha256: d7ed2f9e50061c0a13aba164e83038d97de0708f4afee5133ec15accc655407b}
  - {path: push/v1/024.png, size: 19019, sha256: 7b341caeb7f4a3cb3d5575359f903d8b901bd3c44b1fb998b1a3176024032440}
  - {path: push/v1/025.png, size: 19058, sha256: d2f8e32b75e64f7dc47ddfc2ab8b7c8a0d29e9856784e5a5d50b9fb003d89624}
  - {path: push/v1/026.png, size: 19038, sha256: 854d7b93ef68173897873497fb6ead243d57e4b55ce33a693777345992a69517}
  - {path: push/v1_human/000.png, size: 17409, sha256: c8584a615154975468d19795726e5b458f8083babcc1a295570bd840d107362f}
  - {path: push/v1_human/001.png, size: 17474, sha256: 3ea95bf504f69c7cf4f9f63095d20763ab33adddfa12a0ca69c133b0f8bdd161}
  - {path: push/v1_human/002.png, size: 17559, sha256: 04cabf68363373b8aefa94ff1c3b9afac5aa5c2a86aa84e7b7f3b689c95f8d46}
  - {path: push/v1_human/003.png, size: 17667, sha256: 434703f2286c41b1544d5e79e1fc5b9bc873279261a307a9a78c5da041441eb4}
  - {path: push/v1_human/004.png, size: 17730, sha256: 337fe75b66dbaedc2c146caead425f3e038409dc7f8c701094d1c9701f7d4122}
  - {path: push/v1_human/005.png, size: 17929, sha256: c7a6f4818f4108cf212065b09e8c7a6c043bc17658b15eae68164121d18a2a99}
  - {path: push/v1_human/006.png, size: 18106, sha256: 0b381c3ba97e8acdaabbe43c937017dc5d248c762935f251e09747620b882f05}
  - {path: push/v1_human/007.png, size: 18089, sha256: 823b13474527e40b183c47ce25b06a0663cc674fb65c50e336e18ea6e9dec333}
  - {path: push/v1_human/008.png, size: 18249, sha256: a79afd930d4414a948166a632ee096db5d75e37386d0f3b8b3dfa6da3f4e3f4a}
  - {path: push/v1_human/009.png, size: 18422, sha256: e818ae9d6b3af426b8809c756242dc4a7c6e1224a73bcffd58d79521ba026029}
  - {path: push/v1_human/010.png, size: 18453, sha256: b2b344de52844c844f2457c2ec93b48a5955220dda021be960d7a41f9f9afb1f}
  - {path: push/v1_human/011.png, size: 18564, sha256: af14c6e30e721b25672eedfd17fb5eded98990efae466013880963632b1a54c6}
  - {path: push/v1_human/012.png, size: 18688, sha256: 683453f3503a2e7e15c15b1f71e5b822c7d20fc65e1b381d5fcd92eb2293a376}
  - {path: push/v1_human/013.png, size: 18682, sha256: 4a8931f44115ad9d2475fefe51b12aaf65b9b634c0b8ecc6d1d58d221f63e758}
  - {path: push/v1_human/014.png, size: 18723, sha256: b6829e48de385cdc62db463cfb69480e18b60f612c480e24c9283cb647282717}
  - {path: push/v1_human/015.png, size: 18734, sha256: 983e6f3187b8e395e0d104a0253c39eb7e7df940cbf9d6686e487f7d1c2c931c}
  - {path: push/v1_human/016.png, size: 18834, sha256: 2e81f5c8930d3f970899a02e5cfc5df5b83799e64d27a359dbbdfa96921a2ff9}
  - {path: push/v1_human/017.png, size: 18889, sha256: 8241f2998b3a88bb1804d1d6fc456a527dd88fffaa7d4ad4b0dbaf5a701d815f}
  - {path: push/v1_human/018.png, size: 18985, sha256: 138eae79a46d5e24893423ae5b6dd94a5236a2dfcdb17c2785ba2e4e17385abe}
  - {path: push/v1_human/019.png, size: 19053, sha256: 696b1dc7eac767bd6fca262275e4baff414a8af402d9dc9d5dba052d1140b7f7}
  - {path: push/v1_human/020.png, size: 19027, sha256: c8d0d7c0f795f972085214eda140de924c86ff167f0079de12dd7fbdbc7c078f}
  - {path: push/v1_human/021.png, size: 19219, sha256: 850186e734fa476ebb0e5951ff54a3554e695bbb561f3861526d433a0a3d3311}
  - {path: push/v1_human/022.png, size: 19155, sha256: dcd15e7747a375bc8b5cb6db7ffe16020a2c58e492dc99af7155287e73826eb9}
  - {path: push/v1_human/023.png, size: 19143, sha256: 3f5230bc4ea0c15a96ef7e53a4dc74908f6e274fe49d8d5d8180b6c0aa91e9a6}
  - {path: push/v1_human/024.png, size: 19153, sha256: 98dfc375aad524ace76240a8d640bf74694a167ecfbb4da765709fd40b58d93a}
  - {path: push/v2_0deg/000.png, size: 17427, sha256: 67860bb5457fa2edfa25f76552e499facb48350261afbff1e4416e8a0e177059}
  - {path: push/v2_0deg/001.png, size: 17291, sha256: 9b68945324e34ce0d8334735980932229cf65e012dce5b22008ba666f442bcc2}
  - {path: push/v2_0deg/002.png, size: 17381, sha256: f4d688c7f3c9fb4e38b974c251355e67ffa48a34807e6d119e1db8e43a6e35b9}
  - {path: push/v2_0deg/003.png, size: 17359, sha256: 9432472e7671f4ed37d8efd37811cfebe35c483974c1cf7a4e6e4bea1fb5745f}
  - {path: push/v2_0deg/004.png, size: 17399, sha256: 22138eab889292d99f5befc89c6bea7bdcdce6dbb96edb43047b329102cfef6b}
  - {path: push/v2_0deg/005.png, size: 17461, sha256: a0419c2d669e148e0399cffd02763b44ac1468f0f8cb0f54184629faf80fb303}
  - {path: push/v2_0deg/006.png, size: 17752, sha256: 2b836e3b68552eab034cc867815d3a31025d782477c1ed2c79323ed3e07c544d}
  - {path: push/v2_0deg/007.png, size: 18036, sha256: f49e6e0c2d651a01432cc7575db3ea32bca7fdfe2b882cbb801fa96752d3408c}
  - {path: push/v2_0deg/008.png, size: 18433, sha256: ea83f849ef44ec1f61fa4ddce797d6a4f2b7bbf764d8153c5540e76cbf004053}
  - {path: push/v2_0deg/009.png, size: 18538, sha256: 5bfd88be2ff2d6fc5f13005a8228a5517bc2e2a37b26c7a03fa176e14cde67df}
  - {path: push/v2_0deg/010.png, size: 18640, sha256: e28bd7a8da8928d5ac41e740554831fb46ddd91d6e444fbf201d7b3814456e85}
  - {path: push/v2_0deg/011.png, size: 18604, sha256: 186441eae175121ca5080cd0b164f9694bfcbae492829ea04ec84815ae913144}
  - {path: push/v2_0deg/012.png, size: 18751, sha256: eb08d02c1ae86c37201b4b8235d0bbed4df13eb6b13f6da9313e9cf5179aa040}
  - {path: push/v2_0deg/013.png, size: 18783, sha256: df17186cee6a5804edfe44b6d419bf90680656cb460c4e539e12a147f8a36788}
  - {path: push/v2_0deg/014.png, size: 18791, sha256: 0a95421b7151084ef70ab0d520f17268a9b5a2d777bbe7b91ff435ccc2c61840}
  - {path: push/v2_0deg/015.png, size: 18784, sha256: 77c2589cef5de82d974fae2cc3d31d96c7ca2e47545bfbc91e0d00908db877a6}
  - {path: push/v2_0deg/016.png, size: 18751, sha256: 83311d5fa18cff77c93981f905df6f9e4bd797856f27fca698a0e01e03b99c6b}
  - {path: push/v2_0deg/017.png, size: 18857, sha256: c17edb69af4f2f7713295b00601c7919eb0575821756c379c6c4556925ff1bd0}
  - {path: push/v2_0deg/018.png, size: 18835, sha256: 96f010b87af968346a64daf9ad430a73032d34d81217914e7fc9f81cda0c010d}
  - {path: push/v2_0deg/019.png, size: 18979, sha256: 819a32ccb744d455ec2e0a07f7d13fdde490f3975e448b0b9e57b8b639e89a72}
  - {path: push/v2_0deg/020.png, size: 18921, sha256: d77aaa3c473db891147e2b56cfe3139d4bdff5423b3e34088fc1ea83a63b6379}
  - {path: push/v2_0deg/021.png, size: 18934, sha256: 714feda50b85aa405628c9f0d8b1c436ca7a72c0d9c520444711bd4ec933d407}
  - {path: push/v2_0deg/022.png, size: 19011, sha256: b1af613b58905155bf70d60da0cde1990d58157c16edd5c75093d0941d46e93b}
  - {path: push/v2_0deg/023.png, size: 19060, sha256: d7ed2f9e50061c0a13aba164e83038d97de0708f4afee5133ec15accc655407b}
  - {path: push/v2_0deg/024.png, size: 19019, sha256: 7b341caeb7f4a3cb3d5575359f903d8b901bd3c44b1fb998b1a3176024032440}
  - {path: push/v2_0deg/025.png, size: 19058, sha256: d2f8e32b75e64f7dc47ddfc2ab8b7c8a0d29e9856784e5a5d50b9fb003d89624}
  - {path: push/v2_0deg/026.png, size: 19038, sha256: 854d7b93ef68173897873497fb6ead243d57e4b55ce33a693777345992a69517}
  - {path: push/v2_rotated_demo/000.png, size: 16304, sha256: c07ced4835e77f97c53e7734cae073bf92e0d7d8092c89b2da0b21ccf8734d58}
  - {path: push/v2_rotated_demo/001.png, size: 16191, sha256: dbb7452516c748cf1b998966ce8982f2cb89d838709c77462f30033d5b1d1e6a}
  - {path: push/v2_rotated_demo/002.png, size: 16213, sha256: 0c938b18c1ee0212d1a81e5be0913b399c0af9a0763b4b1b94d6a60ed313df6c}
  - {path: push/v2_rotated_demo/003.png, size: 16376, sha256: 5f66a75b811d546472c479e0edb53f433fd0578f6433e9a5437ea8f1c7f17877}
  - {path: push/v2_rotated_demo/004.png, size: 16402, sha256: 1b9a8b089cdfecff7dc8f443c7a4136e3fb895aa38cc07f6c90a829494ba6e83}
  - {path: push/v2_rotated_demo/005.png, size: 16415, sha256: bf3549faec497dd0cc53cad5b63c40d490d24fd33afb54a0b2c9b91cf8b7310b}
  - {path: push/v2_rotated_demo/006.png, size: 16600, sha256: ab3f2afce141f1f93b34dcb2ca1e3f8740a87ab7d950441db375bd39a374849e}
  - {path: push/v2_rotated_demo/007.png, size: 16721, sha256: cdb8ec959f6625982137e246114482015105cc962103d87930d128357d28df10}
  - {path: push/v2_rotated_demo/008.png, size: 16762, sha256: f170156278192cfc47f37b4db25382583c94accbb5595e1c66d44cebb95a9b68}
  - {path: push/v2_rotated_demo/009.png, size: 16887, sha256: 1192142d0b9db1be9c83a5aa847d121d5ebe228ab45caa0ff79a8a31fd58218b}
  - {path: push/v2_rotated_demo/010.png, size: 16815, sha256: d1915416d3951bdd8c4b016ddbd152f1e90e1e88475d35d1f38cb383eee6ece4}
  - {path: push/v2_rotated_demo/011.png, size: 16800, sha256: 70bc0d0da57eb5f27ff37b565c8f83cf68f6caf9ea0b3fcd0c7efff55800eef5}
  - {path: push/v2_rotated_demo/012.png, size: 16887, sha256: 03d54f193f34b0ce602895e5258d87b5b50b86fde0b8629493408ed56e771269}
  - {path: push/v2_rotated_demo/013.png, size: 16829, sha256: acf51ee52b2203e4de57d2d587b91765b3c5cd0b4cc3cbeb15f1a48e8aa8a1f7}
  - {path: push/v2_rotated_demo/014.png, size: 16877, sha256: bf036be9487a163a75896dbaa4366a59b3678578c520f1506b6f30e485f6852d}
  - {path: push/v2_rotated_demo/015.png, size: 16932, sha256: 98389e17c33c677786406e61049e2392f2935410d15a89f082f05bf05ed69096}
  - {path: push/v2_rotated_demo/016.png, size: 16922, sha256: 9a0edd7d79822693132eb329c494f1e93e7c2aa0025555251c43c3c594b1b547}
  - {path: push/v2_rotated_demo/017.png, size: 16957, sha256: 86f11d89d1f17bf600697d45828dcffa2d2fa727c04be02b697967bfbf5a3e2d}
  - {path: push/v2_rotated_demo/018.png, size: 16975, sha256: ab6fa0d70ab9efcec9a7156e15b2ec22e55d50217be2b683d708789b4fa95ae9}
  - {path: push/v2_rotated_demo/019.png, size: 17134, sha256: 307f38222c841beed00430e6751d77ba920715251065d9d6427408344e1619da}
  - {path: push/v2_rotated_demo/020.png, size: 17096, sha256: 4d8491217f04a0b44eff5878ab1d663193c693636eb34cb1e6eb39017f056668}
  - {path: push/v2_rotated_demo/021.png, size: 17036, sha256: 26c104d34457a4e0582810c34ec878c9324104eb9d550efbab1b6e54294782a7}
  - {path: push/v2_rotated_demo/022.png, size: 17048, sha256: 493d44e48d288f38c312a0dddc02f8f068c672eac3f430303b63ef14d6e5f3e9}
  - {path: push/v2_rotated_demo/023.png, size: 17071, sha256: f2a1ee68016174d8f51cacd303c16d9a9ec1f6b05a41beede95ce94654b60093}
  - {path: push/v2_rotated_demo/024.png, size: 17008, sha256: c15a1bd6ea84ba5628cbcadd0275e535ebf7bb5c66e081704113c9457ebc8981}
  - {path: push/v2_rotated_demo/025.png, size: 17117, sha256: 608a373e1de33b59a41a6d52587bc4f42dbac40b4c627abea002c13774d119c0}
  - {path: push/v2_rotated_demo/026.png, size: 17006, sha256: 0d1f788f19cd0d095522e171fb6343508f087d65454d6db2749ccc55a0350d3f}
  - {path: strike/v1/000.png, size: 14458, sha256: ad7cda82f7806a820d699d838cb36d7b0450880dac4ab79c07860fc0814aa910}
  - {path: strike/v1/001.png, size: 14500, sha256: 2a943b81447a5c79b3502c49723ea2ffcd2fcb080b4f2dfb61827ea4dd4c5a3e}
  - {path: strike/v1/002.png, size: 14500, sha256: 2a943b81447a5c79b3502c49723ea2ffcd2fcb080b4f2dfb61827ea4dd4c5a3e}
  - {path: strike/v1/003.png, size: 14509, sha256: 2932a244bb4367a969dbbbdee06a39e8e5382a3101986e4632e819815aab34b0}
  - {path: strike/v1/004.png, size: 14763, sha256: c58109a0ab8250c52358b839f6795542bb9794a05f045d33e7661ec0c86836de}
  - {path: strike/v1/005.png, size: 14696, sha256: 6135aec07c95c3c91ecada5435e71c822390ced00b5f136dccd820bc77767fbf}
  - {path: strike/v1/006.png, size: 14904, sha256: b90eb1e76bab22b81f07201be8339d4d72dcd2df99c0b611f18cbf36e570c2ad}
  - {path: strike/v1/007.png, size: 14904, sha256: b90eb1e76bab22b81f07201be8339d4d72dcd2df99c0b611f18cbf36e570c2ad}
  - {path: strike/v1/008.png, size: 14558, sha256: 9d0ccdfdb7ea3fdd6e39bccd4105bafa7fee2643eff9a83c6cedde8fe66ff9e7}
  - {path: strike/v1/009.png, size: 14558, sha256: 9d0ccdfdb7ea3fdd6e39bccd4105bafa7fee2643eff9a83c6cedde8fe66ff9e7}
  - {path: strike/v1/010.png, size: 14559, sha256: 68155aa41fc3a719b57bc1c09b369281d6548ad83bd94a48e6dca83482d71f55}
  - {path: strike/v1/011.png, size: 14559, sha256: 68155aa41fc3a719b57bc1c09b369281d6548ad83bd94a48e6dca83482d71f55}
  - {path: strike/v1/012.png, size: 15168, sha256: 109ddf2f1b86b32539eb075828bd098d36becc7670c13632ebed479b5574903d}
  - {path: strike/v1/013.png, size: 15168, sha256: 109ddf2f1b86b32539eb075828bd098d36becc7670c13632ebed479b5574903d}
  - {path: strike/v1/014.png, size: 15168, sha256: 109ddf2f1b86b32539eb075828bd098d36becc7670c13632ebed479b5574903d}
  - {path: strike/v1/015.png, size: 15168, sha256: 109ddf2f1b86b32539eb075828bd098d36becc7670c13632ebed479b5574903d}
  - {path: strike/v1/016.png, size: 15168, sha256: 109ddf2f1b86b32539eb075828bd098d36becc7670c13632ebed479b5574903d}
  - {path: strike/v1/017.png, size: 15168, sha256: 109ddf2f1b86b32539eb075828bd098d36becc7670c13632ebed479b5574903d}
  - {path: strike/v1/018.png, size: 15089, sha256: a52abb63f9e9fd0eaec07f4edd975edbc180cc58b9d5d55fadd184cd5bc733c7}
  - {path: strike/v1/019.png, size: 15089, sha256: a52abb63f9e9fd0eaec07f4edd975edbc180cc58b9d5d55fadd184cd5bc733c7}
  - {path: strike/v1/020.png, size: 15089, sha256: a52abb63f9e9fd0eaec07f4edd975edbc180cc58b9d5d55fadd184cd5bc733c7}
  - {path: strike/v1/021.png, size: 15089, sha256: a52abb63f9e9fd0eaec07f4edd975edbc180cc58b9d5d55fadd184cd5bc733c7}
  - {path: strike/v1/022.png, size: 15052, sha256: 03e4bdb644e9b7fd87893acef28aa08491813e1da1c84a564f7027991d069a2e}
  - {path: strike/v1/023.png, size: 15052, sha256: 03e4bdb644e9b7fd87893acef28aa08491813e1da1c84a564f7027991d069a2e}
  - {path: strike/v1/024.png, size: 15052, sha256: 03e4bdb644e9b7fd87893acef28aa08491813e1da1c84a564f7027991d069a2e}
  - {path: strike/v2/000.png, size: 14082, sha256: 3314b6122b6480dc95c101c7f79e5f7eac29b2bac8a98d12cf4faa599855eb95}
  - {path: strike/v2/001.png, size: 14102, sha256: 736846826ce9b4dc4bbc483db3ef8b3fb960dc003a6e8d389145759a86f5abe9}
  - {path: strike/v2/002.png, size: 14102, sha256: 736846826ce9b4dc4bbc483db3ef8b3fb960dc003a6e8d389145759a86f5abe9}
  - {path: strike/v2/003.png, size: 14067, sha256: b5d192343f8c6af91d62876e6536094c59705ac5ae56b235b906d5fef6d1f9f9}
  - {path: strike/v2/004.png, size: 14048, sha256: 2473a8089dc58072501e52987434d293c7bfde097edaeeac6980164817501e2f}
  - {path: strike/v2/005.png, size: 14124, sha256: d95f5d81abd8ab51d3043695a0ca70c060b70d2a5da71aee71126ba363b9d087}
  - {path: strike/v2/006.png, size: 14241, sha256: 8e8258d1358f759afe3ba8b07ce60ade502e9cf0f60e3ef1a62b34a68f8bea48}
  - {path: strike/v2/007.png, size: 14241, sha256: 8e8258d1358f759afe3ba8b07ce60ade502e9cf0f60e3ef1a62b34a68f8bea48}
  - {path: strike/v2/008.png, size: 14186, sha256: ed63a1fe9e4591cd76ea520482c61f20d33e04b48d1f1e4d4731e637b8d1511e}
  - {path: strike/v2/009.png, size: 14186, sha256: ed63a1fe9e4591cd76ea520482c61f20d33e04b48d1f1e4d4731e637b8d1511e}
  - {path: strike/v2/010.png, size: 14288, sha256: 67deffff355b3d93b8f8a06740f2c0920c372ae45e01c5c61d9e563ad0c4da22}
  - {path: strike/v2/011.png, size: 14288, sha256: 67deffff355b3d93b8f8a06740f2c0920c372ae45e01c5c61d9e563ad0c4da22}
  - {path: strike/v2/012.png, size: 14920, sha256: e708efd6096d032651119b89f9666775c4aa502251743eba0d924250b92e90b2}
  - {path: strike/v2/013.png, size: 14920, sha256: e708efd6096d032651119b89f9666775c4aa502251743eba0d924250b92e90b2}
  - {path: strike/v2/014.png, size: 14920, sha256: e708efd6096d032651119b89f9666775c4aa502251743eba0d924250b92e90b2}
  - {path: strike/v2/015.png, size: 14920, sha256: e708efd6096d032651119b89f9666775c4aa502251743eba0d924250b92e90b2}
  - {path: strike/v2/016.png, size: 14920, sha256: e708efd6096d032651119b89f9666775c4aa502251743eba0d924250b92e90b2}
  - {path: strike/v2/017.png, size: 14920, sha256: e708efd6096d032651119b89f9666775c4aa502251743eba0d924250b92e90b2}
  - {path: strike/v2/018.png, size: 15045, sha256: ba8e9e3e856d765249eac31b0297fbf3ccc0639249193ba5f53ba962c8fde7f7}
  - {path: strike/v2/019.png, size: 15045, sha256: ba8e9e3e856d765249eac31b0297fbf3ccc0639249193ba5f53ba962c8fde7f7}
  - {path: strike/v2/020.png, size: 15045, sha256: ba8e9e3e856d765249eac31b0297fbf3ccc0639249193ba5f53ba962c8fde7f7}
  - {path: strike/v2/021.png, size: 15045, sha256: ba8e9e3e856d765249eac31b0297fbf3ccc0639249193ba5f53ba962c8fde7f7}
  - {path: strike/v2/022.png, size: 15053, sha256: 670d86d5540363c5880875db9bcc21749ee9e4da0aef268ce3bad7786f25b303}
  - {path: strike/v2/023.png, size: 15053, sha256: 670d86d5540363c5880875db9bcc21749ee9e4da0aef268ce3bad7786f25b303}
  - {path: strike/v2/024.png, size: 15053, sha256: 670d86d5540363c5880875db9bcc21749ee9e4da0aef268ce3bad7786f25b303}
  - {path: sweep/sweep_v1/000.png, size: 19542, sha256: 2d460b226522d83117471f2b69132495cc694ac5df4d7155b488af40f437180a}
  - {path: sweep/sweep_v1/001.png, size: 19542, sha256: 2d460b226522d83117471f2b69132495cc694ac5df4d7155b488af40f437180a}
  - {path: sweep/sweep_v1/002.png, size: 19542, sha256: 2d460b226522d83117471f2b69132495cc694ac5df4d7155b488af40f437180a}
  - {path: sweep/sweep_v1/003.png, size: 19571, sha256: 255dbaafc2c34a11affc1d8ca9b4ace0f49ef012823bef5ced9f24d93979185d}
  - {path: sweep/sweep_v1/004.png, size: 19655, sha256: 19d5de1d40914b3cc3792eb9e1096c0d480ca6603d3bdb3dc823bad56630169e}
  - {path: sweep/sweep_v1/005.png, size: 19655, sha256: 19d5de1d40914b3cc3792eb9e1096c0d480ca6603d3bdb3dc823bad56630169e}
  - {path: sweep/sweep_v1/006.png, size: 19816, sha256: 4f8ba42e2adba10c8cb9c3e501c9074722af4eb27cacd256d93965835dd497c9}
  - {path: sweep/sweep_v1/007.png, size: 19279, sha256: 1d502e7ae999621bf1f0d77b97c81caf8b770695421d3422494a42cdfdfde9af}
  - {path: sweep/sweep_v1/008.png, size: 19279, sha256: 1d502e7ae999621bf1f0d77b97c81caf8b770695421d3422494a42cdfdfde9af}
  - {path: sweep/sweep_v1/009.png, size: 19279, sha256: 1d502e7ae999621bf1f0d77b97c81caf8b770695421d3422494a42cdfdfde9af}
  - {path: sweep/sweep_v1/010.png, size: 18473, sha256: 9b09e6aacc0604ab008ba1771b256f0d4d0267973533979df575d5660973b2b5}
  - {path: sweep/sweep_v1/011.png, size: 18473, sha256: 9b09e6aacc0604ab008ba1771b256f0d4d0267973533979df575d5660973b2b5}
  - {path: sweep/sweep_v1/012.png, size: 18473, sha256: 9b09e6aacc0604ab008ba1771b256f0d4d0267973533979df575d5660973b2b5}
  - {path: sweep/sweep_v1/013.png, size: 18820, sha256: 65d8dc5ef7a22600f3c94bca890949aeb1157a38c34f78d23fba943cd9afa431}
  - {path: sweep/sweep_v1/014.png, size: 18820, sha256: 65d8dc5ef7a22600f3c94bca890949aeb1157a38c34f78d23fba943cd9afa431}
  - {path: sweep/sweep_v1/015.png, size: 18820, sha256: 65d8dc5ef7a22600f3c94bca890949aeb1157a38c34f78d23fba943cd9afa431}
  - {path: sweep/sweep_v1/016.png, size: 18534, sha256: cc05031f8e842c2951e202cfa981334017836a687171739fae5beee15b9dc43d}
  - {path: sweep/sweep_v2/000.png, size: 18247, sha256: 81be6b6b2e10c5d077752da603e487c0a4e506bbe39be15579c5aad13817bde4}
  - {path: sweep/sweep_v2/001.png, size: 18358, sha256: 60bac0acdcb8ae2393e64446fa70be5645232b317e676dfe9e2f67f42dc31d17}
  - {path: sweep/sweep_v2/002.png, size: 18358, sha256: 60bac0acdcb8ae2393e64446fa70be5645232b317e676dfe9e2f67f42dc31d17}
  - {path: sweep/sweep_v2/003.png, size: 18376, sha256: 23b8ccfdeffe5e8c36b3d86dd9bd5bd375ce6ff372638cee68e132a25ab64e98}
  - {path: sweep/sweep_v2/004.png, size: 18501, sha256: 6bd397d63f9d513adceb98011fcbf759cff800b6dc8f2bf940b7f40ffffdd28f}
  - {path: sweep/sweep_v2/005.png, size: 18501, sha256: 6bd397d63f9d513adceb98011fcbf759cff800b6dc8f2bf940b7f40ffffdd28f}
  - {path: sweep/sweep_v2/006.png, size: 18567, sha256: 3548960b383a12bba0ac654bfe801009271c5fb53c9433f7493c95a550c9bc9d}
  - {path: sweep/sweep_v2/007.png, size: 18097, sha256: b91e0ae9e1f722d5ffd149fdef4162dacca09dccc76436efd202809f0a47890f}
  - {path: sweep/sweep_v2/008.png, size: 18097, sha256: b91e0ae9e1f722d5ffd149fdef4162dacca09dccc76436efd202809f0a47890f}
  - {path: sweep/sweep_v2/009.png, size: 18097, sha256: b91e0ae9e1f722d5ffd149fdef4162dacca09dccc76436efd202809f0a47890f}
  - {path: sweep/sweep_v2/010.png, size: 17777, sha256: d45315c501d29b4d2d22e90a41469da9bad1ce45be1ecd8ced7927611cec6755}
  - {path: sweep/sweep_v2/011.png, size: 17777, sha256: d45315c501d29b4d2d22e90a41469da9bad1ce45be1ecd8ced7927611cec6755}
  - {path: sweep/sweep_v2/012.png, size: 17777, sha256: d45315c501d29b4d2d22e90a41469da9bad1ce45be1ecd8ced7927611cec6755}
  - {path: sweep/sweep_v2/013.png, size: 18020, sha256: db2c15700447e4bbca252be275d9bdaf2f6ba67d8cf80deb60283af03a48024a}
  - {path: sweep/sweep_v2/014.png, size: 18020, sha256: db2c15700447e4bbca252be275d9bdaf2f6ba67d8cf80deb60283af03a48024a}
  - {path: sweep/sweep_v2/015.png, size: 18020, sha256: db2c15700447e4bbca252be275d9bdaf2f6ba67d8cf80deb60283af03a48024a}
  - {path: sweep/sweep_v2/016.png, size: 17786, sha256: ad0d63de6f46f89bfa6d35be7ba7e09fe767ef2ae8b7572c1eb7d4df8f1f6009}
