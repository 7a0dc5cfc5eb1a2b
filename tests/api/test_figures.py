"""GET /api/figures (api.md "GET /api/figures"): the same data as the figures.json `bopbop figures --out DIR`
writes, made once by the server and then answered from its cache with an ETag."""
import concurrent.futures
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import BOPBOP, ServerTestCase  # noqa: E402

FIRST_REQUESTS = 4  # sent at once to a fresh server: they share the one computation


def differences(served, written, where="$"):
    """Where two JSON documents differ: numbers within 1e-7 relative or 1e-9 absolute, everything
    else exactly. Both sides solve on every core, so today they agree to the bit; solved on
    another number of threads, the gaits warm-start from other neighbours and move within the
    solver's tolerance (3e-9 relative in the mean trunk pitch, 2e-12 m in the pen paths)."""
    if isinstance(written, bool) or isinstance(served, bool) or isinstance(written, str) or written is None:
        return [] if served == written else ["%s: %r != %r" % (where, served, written)]
    if isinstance(written, (int, float)):
        if isinstance(served, (int, float)) and math.isclose(served, written, rel_tol=1e-7, abs_tol=1e-9):
            return []
        return ["%s: %r != %r" % (where, served, written)]
    if isinstance(written, dict):
        if not isinstance(served, dict) or served.keys() != written.keys():
            served_keys = sorted(served) if isinstance(served, dict) else served
            return ["%s: keys %s != %s" % (where, served_keys, sorted(written))]
        return [d for key in written for d in differences(served[key], written[key], "%s.%s" % (where, key))]
    if not isinstance(served, list) or len(served) != len(written):
        return ["%s: %d items != %d" % (where, len(served) if isinstance(served, list) else -1, len(written))]
    return [d for i, (s, w) in enumerate(zip(served, written)) for d in differences(s, w, "%s[%d]" % (where, i))]


class Figures(ServerTestCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        with concurrent.futures.ThreadPoolExecutor(FIRST_REQUESTS) as pool:
            cls.first = list(pool.map(lambda _: cls.server.request("GET", "/api/figures", timeout=120),
                                      range(FIRST_REQUESTS)))

    def test_the_same_data_as_figures_json_of_bopbop_figures(self):
        out = tempfile.mkdtemp(prefix="bopbop-figures-")
        try:
            result = subprocess.run([BOPBOP, "figures", "--out", out], capture_output=True, text=True, timeout=300)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(out, "figures.json")) as f:
                written = json.load(f)
        finally:
            shutil.rmtree(out, ignore_errors=True)
        status, headers, body = self.first[0]
        self.assertEqual(status, 200, body[:500])
        self.assertTrue(headers["content-type"].startswith("application/json"))
        served = json.loads(body)
        self.assertEqual([f["number"] for f in served["figures"]], [4, 5, 6, 7])
        self.assertGreater(sum(len(s["x"]) for f in served["figures"] for p in f["panels"] for s in p["series"]), 1000)
        self.assertEqual(differences(served, written)[:10], [])

    def test_concurrent_first_requests_get_one_and_the_same_body(self):
        statuses = [status for status, _, _ in self.first]
        self.assertEqual(statuses, [200] * FIRST_REQUESTS)
        self.assertEqual(len({headers["etag"] for _, headers, _ in self.first}), 1)
        self.assertEqual(len({body for _, _, body in self.first}), 1)

    def test_later_requests_come_from_the_cache_with_its_etag(self):
        _, first_headers, first_body = self.first[0]
        etag = first_headers["etag"]
        self.assertRegex(etag, r'^"[0-9a-f]{16}"$')
        self.assertEqual(first_headers["cache-control"], "no-cache")
        status, headers, body = self.server.request("GET", "/api/figures")
        self.assertEqual((status, headers["etag"], body), (200, etag, first_body))
        for tag in (etag, "W/" + etag, '"other", ' + etag, "*"):
            status, headers, body = self.server.request("GET", "/api/figures", headers={"If-None-Match": tag})
            self.assertEqual((status, body, headers["etag"]), (304, b"", etag), tag)
        status, _, body = self.server.request("GET", "/api/figures", headers={"If-None-Match": '"0123456789abcdef"'})
        self.assertEqual((status, body), (200, first_body))

    def test_head_and_wrong_method(self):
        status, headers, body = self.server.request("HEAD", "/api/figures")
        self.assertEqual((status, body), (200, b""))
        self.assertEqual(int(headers["content-length"]), len(self.first[0][2]))
        status, headers, _ = self.server.request("POST", "/api/figures")
        self.assertEqual((status, headers["allow"]), (405, "GET"))

    def test_the_openapi_document_describes_the_route(self):
        _, doc = self.server.json("GET", "/api/openapi.json")
        schema = doc["paths"]["/api/figures"]["get"]["responses"]["200"]["content"]["application/json"]["schema"]
        self.assertEqual(schema, {"$ref": "#/components/schemas/Figures"})
        self.assertIn("panels", doc["components"]["schemas"]["Figures"]["properties"]["figures"]["items"]["properties"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
