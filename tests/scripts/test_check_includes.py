"""scripts/check-includes on small trees of its own: it passes a tree that keeps the rule
cli -> api -> (http, study) -> engine, python -> study -> engine and fails, naming the file and
line, on each way of breaking it."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "check-includes")


def tree(files):
    """A temporary source tree: {relative path: text}."""
    root = tempfile.mkdtemp(prefix="bopbop-includes-")
    for path, text in files.items():
        os.makedirs(os.path.join(root, os.path.dirname(path)), exist_ok=True)
        with open(os.path.join(root, path), "w") as f:
            f.write(text)
    return root


def run(root):
    result = subprocess.run([sys.executable, CHECK, root], capture_output=True, text=True)
    return result.returncode, result.stdout


GOOD = {
    "engine/model.hpp": "#pragma once\n",
    "engine/gait.hpp": '#include "model.hpp"\n',
    "server/http/message.hpp": "#include <string>\n",
    "server/study/sweep.hpp": '#include "engine/gait.hpp"\n',
    "server/api/router.hpp": '#include "http/message.hpp"\n#include "study/sweep.hpp"\n#include "engine/model.hpp"\n',
    "server/cli/commands.hpp": '#include "api/router.hpp"\n',
    "server/cli/main.cpp": '#include "commands.hpp"\n',
    "python/src/bindings.hpp": '#include "engine/gait.hpp"\n#include "study/sweep.hpp"\n',
    "python/src/module.cpp": '#include "bindings.hpp"\n',
}


class CheckIncludes(unittest.TestCase):
    def test_a_tree_that_keeps_the_rule_passes(self):
        status, out = run(tree(GOOD))
        self.assertEqual(status, 0, out)

    def test_each_include_across_the_rule_is_named_with_its_line(self):
        for path, text, expected in [
            ("server/http/site.hpp", '#include <map>\n#include "engine/model.hpp"\n', "server/http/site.hpp:2"),
            ("engine/bad.hpp", '#include "api/router.hpp"\n', "engine may not include api"),
            ("server/study/figures.hpp", '#include "http/message.hpp"\n', "study may not include http"),
            ("server/api/x.cpp", '#include "cli/commands.hpp"\n', "api may not include cli"),
            ("server/api/y.cpp", '#include "nowhere.hpp"\n', "no such file"),
            ("python/src/serve.cpp", '#include "api/router.hpp"\n', "python may not include api"),
            ("python/src/site.cpp", '#include "http/message.hpp"\n', "python may not include http"),
            ("server/study/x.cpp", '#include "python/src/bindings.hpp"\n', "study may not include python"),
        ]:
            with self.subTest(path=path):
                status, out = run(tree(dict(GOOD, **{path: text})))
                self.assertEqual(status, 1, out)
                self.assertIn(expected, out)


if __name__ == "__main__":
    unittest.main()
