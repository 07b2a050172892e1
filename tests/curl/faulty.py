"""A service that answers the load mode's requests with planted faults, one kind per scenario, so
that tests/curl/load_faults.sh can show that each of the load mode's checks fails when it should.

    python3 tests/curl/faulty.py PORT

GET /v1/vehicles is a real-looking catalogue (the load mode reads its ids); then:
  /v1/vehicles/{id}               200 application/json, 2 bytes           -> a size failure
  /v1/vehicles/{id}/trajectory    200 text/plain                          -> a media-type failure
  POST /v1/trajectories           200 application/json, the wrong numbers -> a content failure
  POST /v1/equilibrium            500                                     -> a status failure
  POST /v1/batch                  200 application/x-ndjson, 7 items of 8  -> a content failure
"""

import json
import sys
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

IDS = ["geo-metro-1996", "dodge-intrepid-1995"]


class Handler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def answer(self, status, media_type, body):
        data = body.encode()
        self.send_response(status)
        self.send_header("content-type", media_type)
        self.send_header("content-length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def do_GET(self):
        if self.path == "/v1/vehicles":
            vehicles = [{"id": i, "padding": "x" * 100} for i in IDS]
            self.answer(200, "application/json", json.dumps({"count": 2, "vehicles": vehicles}))
        elif self.path.endswith("/trajectory?until_time_s=20"):
            self.answer(200, "text/plain", "t_s " * 300)
        else:
            self.answer(200, "application/json", "{}")

    def do_POST(self):
        body = self.rfile.read(int(self.headers.get("content-length", 0))).decode()
        if self.path == "/v1/trajectories":
            wrong = {"t_s": list(range(201)), "summary": {"stop_reason": "time"},
                     "vehicle": {"id": "dodge-intrepid-1995"}, "rolling_resistance_n": [1.0]}
            self.answer(200, "application/json", json.dumps(wrong) + " " * 1000)
        elif self.path == "/v1/batch":
            items = [json.loads(line) for line in body.splitlines() if line]
            lines = [json.dumps({"id": item["id"], "status": 200, "body": {"equilibrium_speed_kmh": 1}})
                     for item in items[:-1]]
            self.answer(200, "application/x-ndjson", "\n".join(lines) + "\n" + " " * 100)
        else:
            self.answer(500, "application/problem+json", json.dumps({"status": 500}))

    def log_message(self, *args):
        pass


ThreadingHTTPServer(("127.0.0.1", int(sys.argv[1])), Handler).serve_forever()
