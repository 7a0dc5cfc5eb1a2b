"""The built page (web/tools/build.mjs, in the build folder's web/): what `bopbop serve` serves
with no --web, one bundled module and one stylesheet under content-hashed names, each served
gzipped (decoded here by Python's gzip) and cached as immutable, and nothing of node_modules."""
import gzip
import hashlib
import os
import re
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import BOPBOP, Server  # noqa: E402

BUILT = os.environ.get("BOPBOP_WEB_BUILT", "")


class DefaultWebServer(Server):
    """`bopbop serve` as a user starts it: no --web."""

    def start(self):
        self.log = open(self.log_path, "ab")
        self.process = subprocess.Popen([BOPBOP, "serve", "--port", "0", "--data", self.data],
                                        stdout=subprocess.PIPE, stderr=self.log)
        self.port = int(re.search(r"http://127\.0\.0\.1:(\d+)/", self.process.stdout.readline().decode()).group(1))
        return self


@unittest.skipUnless(os.path.isfile(os.path.join(BUILT, "index.html")), "no built page (BOPBOP_WEB_BUILT)")
class BuiltPage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(os.path.join(BUILT, "index.html"), "rb") as f:
            cls.html = f.read()
        cls.server = DefaultWebServer(web=BUILT).start()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def assets(self):
        names = re.findall(rb'(?:src|href)="(assets/[^"]+)"', self.html)
        return [name.decode() for name in names]

    def test_the_default_web_is_the_built_page(self):
        status, headers, body = self.server.request("GET", "/")
        self.assertEqual((status, body), (200, self.html))
        self.assertEqual(headers["cache-control"], "no-cache")

    def test_one_module_one_stylesheet_no_import_map_no_node_modules(self):
        self.assertEqual(len(re.findall(rb"<script\b", self.html)), 1)
        self.assertRegex(self.html, rb'<script type="module" src="assets/main\.[0-9a-f]{16}\.js"></script>')
        self.assertEqual(len(re.findall(rb'rel="stylesheet"', self.html)), 1)
        self.assertNotIn(b"importmap", self.html)
        self.assertNotIn(b"modulepreload", self.html)
        self.assertNotIn(b"node_modules", self.html)
        policy = re.search(rb'http-equiv="Content-Security-Policy" content="([^"]*)"', self.html).group(1)
        self.assertIn(b"script-src 'self';", policy)
        self.assertNotIn(b"unsafe", policy)
        self.assertEqual(self.server.request("GET", "/node_modules/three/build/three.core.js")[0], 404)
        self.assertEqual(self.server.request("GET", "/main.js")[0], 404)

    def test_assets_gzipped_hashed_and_immutable(self):
        self.assertEqual(len(self.assets()), 2, self.assets())
        for name in self.assets():
            with open(os.path.join(BUILT, name), "rb") as f:
                data = f.read()
            self.assertIn(hashlib.sha256(data).hexdigest()[:16], name)
            status, headers, body = self.server.request("GET", "/" + name, headers={"Accept-Encoding": "gzip"})
            self.assertEqual(status, 200, name)
            self.assertEqual(headers.get("content-encoding"), "gzip", name)
            self.assertEqual(headers["cache-control"], "public, max-age=31536000, immutable", name)
            self.assertEqual(gzip.decompress(body), data, name)
            status, headers, body = self.server.request("GET", "/" + name)
            self.assertEqual((status, body), (200, data), name)
            self.assertNotIn("content-encoding", headers)

    def test_the_page_itself_gzipped_keeps_its_policy(self):
        _, plain, _ = self.server.request("GET", "/")
        status, zipped, body = self.server.request("GET", "/", headers={"Accept-Encoding": "gzip"})
        self.assertEqual((status, zipped.get("content-encoding")), (200, "gzip"))
        self.assertEqual(gzip.decompress(body), self.html)
        self.assertEqual(zipped["content-security-policy"], plain["content-security-policy"])
        self.assertIn("script-src 'self';", plain["content-security-policy"])


class BuildScript(unittest.TestCase):
    """The build on its own, into a temporary folder: the same bytes twice (the hashes are of the
    content), and a folder inside web/ refused."""

    script = os.path.join(os.environ.get("BOPBOP_SOURCE", "."), "web", "tools", "build.mjs")

    @unittest.skipUnless(os.path.isfile(os.path.join(BUILT, "index.html")), "no built page (BOPBOP_WEB_BUILT)")
    def test_reproducible(self):
        outputs = []
        with tempfile.TemporaryDirectory() as tmp:
            for run in ("a", "b"):
                out = os.path.join(tmp, run)
                subprocess.run(["node", self.script, out], check=True, stdout=subprocess.DEVNULL)
                files = {}
                for folder, _, names in os.walk(out):
                    for name in names:
                        with open(os.path.join(folder, name), "rb") as f:
                            files[os.path.relpath(os.path.join(folder, name), out)] = f.read()
                outputs.append(files)
        self.assertEqual(outputs[0], outputs[1])
        self.assertIn("index.html.gz", outputs[0])

    def test_refuses_an_output_inside_web(self):
        web = os.path.dirname(os.path.dirname(self.script))
        answer = subprocess.run(["node", self.script, os.path.join(web, "built")], capture_output=True, text=True)
        self.assertEqual(answer.returncode, 2, answer.stderr)
        self.assertFalse(os.path.exists(os.path.join(web, "built")))


if __name__ == "__main__":
    unittest.main()
