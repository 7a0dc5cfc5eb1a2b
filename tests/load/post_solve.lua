-- wrk script: POST /api/solve with a small gait (docs/performance.md, "Server").
wrk.method = "POST"
wrk.body = '{"step_period": 0.8, "step_length": 0.22}'
wrk.headers["Content-Type"] = "application/json"
