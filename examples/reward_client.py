#!/usr/bin/env python3
"""A client of `o2a serve` (thesis §4.4.2) in Python's standard library only.

The execution system of a robot lab calls the reward server like this: at
the start of a learning run, `new_run`; for every trial, `new_trial`, then
each camera frame as it is recorded (`send_frame`, PNG or JPEG bytes), and
at the end of the motion `completed`, which answers with the reward
r = -||x_demo - x_trial||. In a ROS node, call `send_frame` from the image
topic's callback (e.g. with the bytes of a `sensor_msgs/CompressedImage`
whose format is png or jpeg) and `completed` when the trajectory action
reports success; the optimiser (STO, §4.4.1) keeps the candidate of least
cost C = r^2.

As a command: python3 examples/reward_client.py --server URL --token-file F FRAMES_DIR
sends the frames of FRAMES_DIR (sorted by name) as one trial and prints the
server's Reward message as JSON.
"""

import argparse
import json
import os
import sys
import urllib.error
import urllib.request

SCHEMA = 1


class RewardServerError(Exception):
    """An HTTP error from the server: its status, code and message."""

    def __init__(self, status, code, message):
        super().__init__(f"HTTP {status} {code}: {message}")
        self.status, self.code, self.message = status, code, message


class RewardClient:
    def __init__(self, server, token, timeout=600):
        self.server = server.rstrip("/")
        self.token = token
        self.timeout = timeout

    def _call(self, method, path, body=None, content_type="application/json"):
        req = urllib.request.Request(self.server + path, data=body, method=method)
        req.add_header("Authorization", "Bearer " + self.token)
        if body is not None:
            req.add_header("Content-Type", content_type)
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as resp:
                text = resp.read().decode()
                return json.loads(text) if text else None
        except urllib.error.HTTPError as e:
            text = e.read().decode()
            try:
                err = json.loads(text)
                raise RewardServerError(e.code, err["error"], err["message"]) from None
            except (ValueError, KeyError):
                raise RewardServerError(e.code, "http", text) from None

    def ready(self):
        """Ready: the served method, its extractor and the demonstration."""
        return self._call("GET", "/v1/ready")

    def new_run(self, label=None):
        body = json.dumps({"schema": SCHEMA, "label": label}).encode()
        return self._call("POST", "/v1/runs", body)["run"]

    def new_trial(self, run):
        body = json.dumps({"schema": SCHEMA}).encode()
        return self._call("POST", f"/v1/runs/{run}/trials", body)["trial"]

    def send_frame(self, run, trial, data, content_type="image/png"):
        """Image: one encoded frame (image/png or image/jpeg), or a whole
        video file (video/mp4, video/x-msvideo, ...)."""
        return self._call("POST", f"/v1/runs/{run}/trials/{trial}/frames", data, content_type)

    def completed(self, run, trial):
        """Action_completed; answers the Reward message."""
        return self._call("POST", f"/v1/runs/{run}/trials/{trial}/completed", b"{}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--server", required=True)
    ap.add_argument("--token-file", required=True)
    ap.add_argument("frames", help="a folder of PNG or JPEG frames, one trial")
    a = ap.parse_args()
    with open(a.token_file) as f:
        token = f.readline().strip()
    client = RewardClient(a.server, token)
    client.ready()
    run = client.new_run("reward_client.py")
    trial = client.new_trial(run)
    names = sorted(n for n in os.listdir(a.frames) if n.lower().endswith((".png", ".jpg", ".jpeg")))
    if not names:
        sys.exit(f"{a.frames}: no .png or .jpg frames")
    for n in names:
        with open(os.path.join(a.frames, n), "rb") as f:
            kind = "image/png" if n.lower().endswith(".png") else "image/jpeg"
            client.send_frame(run, trial, f.read(), kind)
    print(json.dumps(client.completed(run, trial)))


if __name__ == "__main__":
    main()
