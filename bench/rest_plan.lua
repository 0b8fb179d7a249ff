-- wrk script: POST the demo plan (bench/README or the README's Numbers say how to run it).
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"map": "demo", "start": [4, 11.5], "goal": [76, 31.5]}'
