"""Static files, precompressed and cached (api.md, "Everything else: the front end"): a `<file>.gz`
beside a file is sent with Content-Encoding: gzip when Accept-Encoding allows it, decoded here by
Python's own gzip and compared with the file; ETags and 304 for either form; the year-long
immutable caching of assets/<name>.<hash>.<ext> only; and no way out of the folder through a .gz."""
import gzip
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from bopbop_server import Server, raw_request, status_of  # noqa: E402

HASHED = "/assets/app.0123456789abcdef.js"
IMMUTABLE = "public, max-age=31536000, immutable"
PAGE = ('<!doctype html><meta http-equiv="Content-Security-Policy" content="default-src \'self\'; '
        'script-src \'self\'"><title>page</title>' + "<p>words words words</p>" * 50)


class PrecompressedFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server()
        web = cls.server.web
        secret = os.path.join(cls.server.dir, "secret.txt.gz")
        with open(secret, "wb") as f:
            f.write(gzip.compress(b"outside web/"))
        cls.files = {"page.html": PAGE.encode(), HASHED[1:]: b"export const a = 1;\n" * 200,
                     "style.css": b"body { margin: 0 }\n" * 100, "assets/plain.js": b"x;\n" * 100,
                     "assets/app.js": b"y;\n" * 100, "sub/app.0123456789abcdef.js": b"z;\n" * 100,
                     "leak.txt": b"inside web/\n"}
        for name, data in cls.files.items():
            os.makedirs(os.path.dirname(os.path.join(web, name)), exist_ok=True)
            with open(os.path.join(web, name), "wb") as f:
                f.write(data)
            if name != "leak.txt":
                with open(os.path.join(web, name + ".gz"), "wb") as f:
                    f.write(gzip.compress(data, mtime=0))
        os.symlink(secret, os.path.join(web, "leak.txt.gz"))  # a .gz that leads out of web/
        cls.server.start()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def get(self, path, encoding=None, **headers):
        if encoding is not None:
            headers["Accept-Encoding"] = encoding
        return self.server.request("GET", path, headers=headers)

    def test_gzip_answer_decodes_to_the_file(self):
        for name, data in self.files.items():
            if name == "leak.txt":
                continue
            status, headers, body = self.get("/" + name, "gzip, deflate, br")
            self.assertEqual(status, 200, name)
            self.assertEqual(headers.get("content-encoding"), "gzip", name)
            self.assertIn("Accept-Encoding", headers.get("vary", ""), name)
            self.assertEqual(int(headers["content-length"]), len(body))
            self.assertEqual(gzip.decompress(body), data, name)

    def test_no_gzip_unless_accepted(self):
        data = self.files["style.css"]
        for encoding in ("identity", "br, deflate", "gzip;q=0", "GZIP; q=0.000", "*;q=0", "gzip;q=0, *", ""):
            status, headers, body = self.get("/style.css", encoding)
            self.assertEqual(status, 200, encoding)
            self.assertNotIn("content-encoding", headers, encoding)
            self.assertIn("Accept-Encoding", headers.get("vary", ""), encoding)
            self.assertEqual(body, data, encoding)
        answer = raw_request(self.server.port, "GET /style.css HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        self.assertNotIn(b"Content-Encoding", answer)
        self.assertTrue(answer.endswith(data))
        for encoding in ("*", "x-gzip", "GZip;q=0.5", "br;q=1, gzip;q=0.1"):
            self.assertEqual(self.get("/style.css", encoding)[1].get("content-encoding"), "gzip", encoding)

    def test_etag_and_304_for_each_form(self):
        _, plain, _ = self.get("/style.css", "identity")
        _, zipped, _ = self.get("/style.css", "gzip")
        self.assertRegex(plain["etag"], r'^"[0-9a-f]{16}"$')
        self.assertNotEqual(plain["etag"], zipped["etag"])
        status, headers, body = self.get("/style.css", "gzip", **{"If-None-Match": zipped["etag"]})
        self.assertEqual((status, body), (304, b""))
        self.assertEqual(headers["etag"], zipped["etag"])
        self.assertNotIn("content-encoding", headers)
        status, _, body = self.get("/style.css", "identity", **{"If-None-Match": plain["etag"]})
        self.assertEqual((status, body), (304, b""))
        # The other form's tag does not match: the client gets the form it asked for.
        status, headers, body = self.get("/style.css", "gzip", **{"If-None-Match": plain["etag"]})
        self.assertEqual((status, headers.get("content-encoding")), (200, "gzip"))
        self.assertEqual(gzip.decompress(body), self.files["style.css"])
        # A file without a .gz has an ETag and 304 too, and says nothing of encodings.
        _, leak, _ = self.get("/leak.txt", "gzip")
        self.assertNotIn("vary", leak)
        self.assertEqual(self.get("/leak.txt", "gzip", **{"If-None-Match": 'W/%s' % leak["etag"]})[0], 304)

    def test_immutable_only_for_hashed_names_under_assets(self):
        for encoding in ("gzip", "identity"):
            self.assertEqual(self.get(HASHED, encoding)[1]["cache-control"], IMMUTABLE, encoding)
            status, headers, _ = self.get(HASHED, encoding, **{"If-None-Match": self.get(HASHED, encoding)[1]["etag"]})
            self.assertEqual((status, headers["cache-control"]), (304, IMMUTABLE))
        for path in ("/page.html", "/style.css", "/assets/plain.js", "/assets/app.js", "/sub/app.0123456789abcdef.js",
                     "/leak.txt", "/"):
            status, headers, _ = self.get(path, "gzip")
            self.assertEqual(status, 200, path)
            self.assertEqual(headers["cache-control"], "no-cache", path)

    def test_a_compressed_page_keeps_its_policy(self):
        _, plain, _ = self.get("/page.html", "identity")
        _, zipped, body = self.get("/page.html", "gzip")
        self.assertEqual(zipped.get("content-encoding"), "gzip")
        self.assertTrue(zipped["content-type"].startswith("text/html"))
        self.assertEqual(zipped["content-security-policy"], plain["content-security-policy"])
        self.assertIn("script-src 'self'", zipped["content-security-policy"])
        self.assertEqual(gzip.decompress(body), PAGE.encode())
        # A 304's headers replace those the browser keeps with the page: it carries the page's policy.
        for encoding, headers in (("identity", plain), ("gzip", zipped)):
            status, answer, _ = self.get("/page.html", encoding, **{"If-None-Match": headers["etag"]})
            self.assertEqual(status, 304, encoding)
            self.assertEqual(answer["content-security-policy"], plain["content-security-policy"], encoding)

    def test_head_gives_the_compressed_length(self):
        _, _, body = self.get(HASHED, "gzip")
        status, headers, data = self.server.request("HEAD", HASHED, headers={"Accept-Encoding": "gzip"})
        self.assertEqual((status, data, headers.get("content-encoding")), (200, b"", "gzip"))
        self.assertEqual(int(headers["content-length"]), len(body))

    def test_no_way_out_through_a_gz(self):
        status, headers, body = self.get("/leak.txt", "gzip")
        self.assertEqual((status, body), (200, b"inside web/\n"))
        self.assertNotIn("content-encoding", headers)
        for path in ("/leak.txt.gz", "/../secret.txt", "/assets/../../secret.txt", "/assets/%2e%2e/%2e%2e/secret.txt",
                     "/%2e%2e/secret.txt.gz"):
            answer = raw_request(self.server.port, "GET %s HTTP/1.1\r\nHost: x\r\nAccept-Encoding: gzip\r\n"
                                 "Connection: close\r\n\r\n" % path)
            self.assertIn(status_of(answer), (400, 404), path)
            self.assertNotIn(gzip.compress(b"outside web/")[10:], answer, path)


if __name__ == "__main__":
    unittest.main()
