"""Tests of the anchoring rules of anchor.py (README.md, "Anchors"), on a small tree in
a temporary folder; run by CTest (mutate_anchor) or `python3 -m unittest` here. The
last test checks that every entry of mutations.txt resolves in this source tree."""
import os
import sys
import tempfile
import textwrap
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import anchor  # noqa: E402

FILES = {
    "host/a.cpp": """\
        int f(int x) {
          return x  +\t1;   // one
        }
        void g() {
          int y = 2;
          if (y) { y = y + 1; }
        }
        """,
    "host/sub/b.cpp": """\
        void h() {
          int y = 2;
          const char* s = "}";  /* } */
          y = y + 1;
        }
        """,
    "host/notes.txt": "int y = 2;\n",
    "kernels/k.cl": "float k(float v) {\n    return v * 2.0f;\n}\n",
    "kernels/shared/s.h": "#define TWO 2\n",
}


def entry(file, frm, to="X", ctx=""):
    return {"name": "t", "file": file, "from": frm, "to": to, "in": ctx, "note": ""}


class AnchorTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        for rel, text in FILES.items():
            path = os.path.join(self.tmp.name, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(textwrap.dedent(text))
        self.tree = anchor.Tree(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def resolve(self, *args, **kw):
        return anchor.resolve(entry(*args, **kw), self.tree)

    def test_whitespace_folded(self):
        loc, why = self.resolve("host/a.cpp", "  return x + 1;  ")
        self.assertIsNone(why)
        self.assertEqual((loc.file, loc.line), ("host/a.cpp", 2))
        # The span is the source's own text, so the mutant replaces exactly it.
        text = self.tree.text("host/a.cpp")
        self.assertEqual(text[loc.start:loc.end], "return x  +\t1;")
        self.assertIn("  X   // one", anchor.apply(text, loc, "X"))

    def test_whitespace_needed_where_the_fragment_has_it(self):
        self.assertIsNone(self.resolve("host/a.cpp", "return x+1;")[0])
        self.assertIsNone(self.resolve("host/a.cpp", "returnx + 1;")[0])

    def test_line_break_is_whitespace(self):
        loc, why = self.resolve("host/a.cpp", "}\nvoid g() {".replace("\n", " "))
        self.assertIsNone(why)
        self.assertEqual(loc.line, 3)

    def test_folder(self):
        # host/ is every source file under it at any depth; notes.txt is not a source.
        self.assertEqual(self.tree.files("host/"), ["host/a.cpp", "host/sub/b.cpp"])
        self.assertEqual(self.tree.files("host"), ["host/a.cpp", "host/sub/b.cpp"])
        loc, why = self.resolve("host/", "const char* s")
        self.assertIsNone(why)
        self.assertEqual(repr(loc), "host/sub/b.cpp:3")

    def test_glob(self):
        self.assertEqual(self.tree.files("kernels/*.cl"), ["kernels/k.cl"])
        self.assertEqual(self.tree.files("kernels/**/*.h"), ["kernels/shared/s.h"])
        self.assertEqual(self.tree.files("host/*.cpp"), ["host/a.cpp"])
        loc, why = self.resolve("kernels/**", "v * 2.0f")
        self.assertEqual(repr(loc), "kernels/k.cl:2")

    def test_no_match_is_stale_and_says_where_it_went(self):
        loc, why = self.resolve("host/", "v * 2.0f")
        self.assertIsNone(loc)
        self.assertIn("`from` not found in host/ (2 files)", why)
        self.assertIn("kernels/k.cl:2", why)
        loc, why = self.resolve("host/", "nowhere at all")
        self.assertIn("nor anywhere in", why)

    def test_no_file_is_stale(self):
        loc, why = self.resolve("host/missing.cpp", "int")
        self.assertIsNone(loc)
        self.assertIn("no file matches", why)
        self.assertIn("no file matches", self.resolve("host/*.hpp", "int")[1])

    def test_two_matches_are_stale_and_listed(self):
        loc, why = self.resolve("host/", "y = y + 1;")
        self.assertIsNone(loc)
        self.assertIn("found 2 times", why)
        self.assertIn("host/a.cpp:6", why)
        self.assertIn("host/sub/b.cpp:4", why)

    def test_overlapping_matches_count(self):
        with open(os.path.join(self.tmp.name, "host/c.cpp"), "w") as f:
            f.write("aaa\n")
        self.assertIn("found 2 times", self.resolve("host/c.cpp", "aa")[1])

    def test_in_narrows_to_the_block(self):
        loc, why = self.resolve("host/", "y = y + 1;", ctx="void h()")
        self.assertIsNone(why)
        self.assertEqual(repr(loc), "host/sub/b.cpp:4")  # the braces in the string and comment do not count
        loc, why = self.resolve("host/", "y = y + 1;", ctx="void g()")
        self.assertEqual(repr(loc), "host/a.cpp:6")

    def test_in_block_ends_at_its_brace(self):
        # f's block ends before g's: y = 2 is not in it, though it is in the file after it.
        loc, why = self.resolve("host/a.cpp", "int y = 2;", ctx="int f(int x)")
        self.assertIsNone(loc)
        self.assertIn("not found in the block after `in` (host/a.cpp:1-3)", why)
        self.assertIn("host/a.cpp:5", why)

    def test_in_must_be_unique(self):
        loc, why = self.resolve("host/", "y = y + 1;", ctx="int y = 2;")
        self.assertIsNone(loc)
        self.assertIn("`in` found 2 times", why)
        self.assertIn("`in` not found", self.resolve("host/", "y", ctx="void nothing()")[1])

    def test_in_without_a_block(self):
        loc, why = self.resolve("kernels/shared/s.h", "2", ctx="#define TWO")
        self.assertIsNone(loc)
        self.assertIn("opens no closed { } block", why)

    def test_invalid(self):
        self.assertIsNotNone(anchor.invalid(entry("host/", "a  +  b", "a + b")))
        self.assertIsNone(anchor.invalid(entry("host/", "a + b", "a - b")))
        self.assertEqual(anchor.invalid(entry("host/", " ", "a")), "`from` is empty")

    def test_load_rejects_unknown_keys(self):
        path = os.path.join(self.tmp.name, "m.txt")
        with open(path, "w") as f:
            f.write("[x]\nfile = host/\nform = a\nto = b\n")
        with self.assertRaisesRegex(ValueError, "unknown key form.*no from"):
            anchor.load(path)

    def test_mutations_txt_resolves_here(self):
        tree = anchor.Tree(os.path.join(HERE, "..", ".."))
        entries = anchor.load(os.path.join(HERE, "mutations.txt"))
        self.assertGreater(len(entries), 0)
        for e in entries:
            loc, why = anchor.resolve(e, tree)
            self.assertIsNone(why, "[%s] is stale: %s (tests/mutate/run.py --check)" % (e["name"], why))
            self.assertIsNone(anchor.invalid(e), e["name"])


if __name__ == "__main__":
    unittest.main()
