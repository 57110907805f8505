"""anchor.py: reads mutations.txt and finds, for each entry, the one place its mistake
goes. Used by run.py; the rules are in README.md ("Anchors") and tested by
test_anchor.py.

An entry's `file` names a file, a folder (every source file under it) or a glob; its
`from` fragment is matched with whitespace folded and must occur exactly once in those
files, or, with `in`, exactly once in the brace block that follows the one occurrence of
the `in` fragment. Anything else makes the entry stale.
"""
import configparser
import glob
import os
import re

# The files a folder stands for.
SOURCE_EXTENSIONS = (".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".cl", ".inc")
# Where a fragment that is not found is looked for, to say where it went.
SOURCE_FOLDERS = ("host", "kernels", "include", "python")
KEYS = {"file", "from", "to", "in", "note"}


def load(path):
    """The entries of a mutations file, in order, as dicts with name, file, from, to,
    in ('' when absent) and note ('' when absent)."""
    cp = configparser.ConfigParser(interpolation=None, comment_prefixes=("#",), inline_comment_prefixes=None,
                                   delimiters=("=",), strict=True)
    cp.optionxform = str
    with open(path) as f:
        cp.read_file(f)
    out = []
    for name in cp.sections():
        sec = cp[name]
        unknown = set(sec) - KEYS
        missing = {"file", "from", "to"} - set(sec)
        if unknown or missing:
            raise ValueError("[%s]: %s" % (name, ", ".join(
                ["unknown key " + k for k in sorted(unknown)] + ["no " + k for k in sorted(missing)])))
        out.append({"name": name, "file": sec["file"].strip(), "from": sec["from"].strip(),
                    "to": sec["to"].strip(), "in": sec.get("in", "").strip(), "note": sec.get("note", "").strip()})
    return out


def fold(fragment):
    """A fragment as a regular expression with whitespace folded: each run of whitespace
    in the fragment matches any run of spaces, tabs and line breaks, and where the
    fragment has none the text must have none; leading and trailing whitespace is
    ignored."""
    tokens = fragment.split()
    if not tokens:
        raise ValueError("empty fragment")
    return re.compile(r"\s+".join(re.escape(t) for t in tokens))


def block_end(text, pos):
    """The index just past the `}` that closes the first `{` at or after pos (braces in
    comments and in string and character literals do not count), or None."""
    depth, i, n = 0, pos, len(text)
    while i < n:
        if text.startswith("//", i):
            i = text.find("\n", i)
            if i < 0:
                return None
            continue
        if text.startswith("/*", i):
            i = text.find("*/", i + 2)
            if i < 0:
                return None
            i += 2
            continue
        c = text[i]
        if c in "\"'":
            i += 1
            while i < n and text[i] != c and text[i] != "\n":
                i += 2 if text[i] == "\\" else 1
        elif c == "{":
            depth += 1
        elif c == "}":
            if depth == 0:
                return None  # the context is in a block that ends before one of its own opens
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    return None


class Location:
    """Where an entry's fragment is: file (relative to the tree's root), the span
    [start, end) in its text and the line it starts on."""

    def __init__(self, file, start, end, line):
        self.file, self.start, self.end, self.line = file, start, end, line

    def __repr__(self):
        return "%s:%d" % (self.file, self.line)


class Tree:
    """A source tree's files, each read once."""

    def __init__(self, root):
        self.root = os.path.abspath(root)
        self._texts = {}

    def files(self, pattern):
        """The files a `file` value names, relative to the root, sorted: a file, a folder
        (every source file under it, at any depth) or a glob (`**` for any depth)."""
        full = os.path.join(self.root, pattern)
        if os.path.isdir(full):
            found = [os.path.join(d, f) for d, _, names in os.walk(full) for f in names
                     if f.endswith(SOURCE_EXTENSIONS)]
        elif any(c in pattern for c in "*?["):
            found = glob.glob(full, recursive=True)
        else:
            found = [full]
        return sorted(os.path.relpath(p, self.root).replace(os.sep, "/") for p in found if os.path.isfile(p))

    def text(self, rel):
        if rel not in self._texts:
            with open(os.path.join(self.root, rel), encoding="utf-8", errors="replace") as f:
                self._texts[rel] = f.read()
        return self._texts[rel]

    def find(self, regex, scopes):
        """Every occurrence, overlapping ones included, of regex in the scopes, each
        (file, start, end): as Locations."""
        hits = []
        for rel, lo, hi in scopes:
            text = self.text(rel)
            m = regex.search(text, lo, hi)
            while m:
                hits.append(Location(rel, m.start(), m.end(), text.count("\n", 0, m.start()) + 1))
                m = regex.search(text, m.start() + 1, hi)
        return hits

    def whole(self, files):
        return [(rel, 0, len(self.text(rel))) for rel in files]

    def elsewhere(self, regex, skip):
        """Where regex occurs in the source folders outside the files in skip."""
        files = [f for d in SOURCE_FOLDERS for f in self.files(d + "/") if f not in skip]
        return self.find(regex, self.whole(files))


def where(hits, limit=4):
    s = ", ".join(repr(h) for h in hits[:limit])
    return s + (" and %d more" % (len(hits) - limit) if len(hits) > limit else "")


def count_text(hits, what, place):
    if not hits:
        return "%s not found in %s" % (what, place)
    return "%s found %d times in %s: %s" % (what, len(hits), place, where(hits))


def resolve(entry, tree):
    """(Location, None) for an entry whose anchor holds, else (None, why it is stale)."""
    files = tree.files(entry["file"])
    if not files:
        return None, "no file matches file = %s" % entry["file"]
    place = entry["file"] if len(files) == 1 else "%s (%d files)" % (entry["file"], len(files))
    scopes = tree.whole(files)
    if entry["in"]:
        ctx = tree.find(fold(entry["in"]), scopes)
        if len(ctx) != 1:
            return None, count_text(ctx, "`in`", place)
        c = ctx[0]
        end = block_end(tree.text(c.file), c.end)
        if end is None:
            return None, "`in` at %r opens no closed { } block" % c
        scopes = [(c.file, c.end, end)]
        place = "the block after `in` (%r-%d)" % (c, tree.text(c.file).count("\n", 0, end) + 1)
    regex = fold(entry["from"])
    hits = tree.find(regex, scopes)
    if len(hits) == 1:
        return hits[0], None
    why = count_text(hits, "`from`", place)
    if not hits:
        other = tree.find(regex, tree.whole(files)) if entry["in"] else []
        other += tree.elsewhere(regex, files)
        why += "; it is at " + where(other) if other else "; nor anywhere in " + " ".join(
            d + "/" for d in SOURCE_FOLDERS)
    return None, why


def invalid(entry):
    """Why an entry is wrong whatever the tree holds, or None."""
    if not entry["from"].split():
        return "`from` is empty"
    if entry["from"].split() == entry["to"].split():
        return "`to` equals `from`"
    return None


def apply(text, loc, to):
    """The text with the located fragment replaced."""
    return text[:loc.start] + to + text[loc.end:]
