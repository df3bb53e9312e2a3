#!/usr/bin/env python3
"""Check that the documentation stands alone (python3 standard library only).

  check_docs.py [--root DIR]     check every *.md below DIR (default: the repository)
  check_docs.py --self-test      prove on made-up files that the checks fail where they should

Scans every *.md below the root, except in .git, build*/ and out/ folders, and reports as
FILE:LINE: MESSAGE:

1. any path that leaves the repository: in prose (outside code blocks and code spans), a
   relative path "../..." that, taken from the file's folder, ends outside the root or at
   nothing; anywhere,
   code blocks included, an absolute path into the folder the repository sits in (where a
   developer's checkout and its neighbours are, which users do not have);
2. every relative link [text](path), [text](path#anchor), ![alt](path) and reference
   definition "[label]: path" (outside code blocks and code spans) whose path does not exist,
   is absolute, or leaves the repository; http://, https:// and mailto: links are not checked;
3. every #anchor into a markdown file (the same file for [text](#anchor)) that is not the
   GitHub-style slug of one of its headings (or an explicit id="..." / name="...").

Prints how many files and links it checked. Exit status 0 when all links resolve, 1 with one
line per problem on stderr, 2 on bad usage.
"""

import argparse
import os
import re
import shutil
import sys
import tempfile
import unicodedata
import urllib.parse

RELATIVE_PATH = re.compile(r'(?<![\w./-])(\.\./[^\s`)\]>"\',;]*)')
IGNORED_SCHEMES = ('http', 'https', 'mailto')

FENCE = re.compile(r'^\s{0,3}(`{3,}|~{3,})')
CODE_SPAN = re.compile(r'(`+)(.+?)\1', re.S)
INLINE_LINK = re.compile(r'!?\[((?:[^\[\]]|\[[^\[\]]*\])*)\]\(\s*(<[^>]*>|[^)\s]*)(?:\s+"[^"]*"|\s+\'[^\']*\')?\s*\)')
REFERENCE_DEF = re.compile(r'^\s{0,3}\[([^\]]+)\]:\s*(<[^>]*>|\S+)', re.M)
ATX_HEADING = re.compile(r'^\s{0,3}(#{1,6})\s+(.*?)\s*(?:\s#+\s*)?$')
SETEXT_UNDERLINE = re.compile(r'^\s{0,3}(=+|-+)\s*$')
EXPLICIT_ID = re.compile(r'<[^>]*\b(?:id|name)\s*=\s*["\']([^"\']+)["\']')
SCHEME = re.compile(r'^([A-Za-z][A-Za-z0-9+.-]*):')


def skip_dir(name):
    return name == '.git' or name == 'out' or name.startswith('build') or name == '__pycache__'


def markdown_files(root):
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if not skip_dir(d))
        for f in sorted(filenames):
            if f.endswith('.md'):
                yield os.path.join(dirpath, f)


def read_lines(path):
    with open(path, encoding='utf-8', errors='replace') as f:
        return f.read().split('\n')


def prose_lines(lines):
    """(line number, text) of the lines outside fenced code blocks."""
    fence = None
    for n, line in enumerate(lines, 1):
        m = FENCE.match(line)
        if fence:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            continue
        if m:
            fence = m.group(1)
            continue
        yield n, line


def paragraphs(lines):
    """(first line number, text) of each run of non-blank lines outside fenced code blocks,
    so that a link or a code span may wrap over lines."""
    block, first, last = [], None, None
    for n, line in prose_lines(lines):
        if line.strip() and (last is None or n == last + 1):
            if not block:
                first = n
            block.append(line)
        else:
            if block:
                yield first, '\n'.join(block)
            block, first = ([line], n) if line.strip() else ([], None)
        last = n
    if block:
        yield first, '\n'.join(block)


def heading_text_to_slug(text):
    """GitHub's anchor for a heading: the rendered text, lower case, without punctuation,
    spaces as hyphens."""
    text = re.sub(r'!?\[((?:[^\[\]]|\[[^\[\]]*\])*)\]\([^)]*\)', r'\1', text)  # links: their text
    text = re.sub(r'<[^>]+>', '', text)  # inline HTML
    text = text.replace('`', '')
    text = re.sub(r'(\*+|(?<!\w)_+|_+(?!\w))', '', text)  # emphasis markers
    text = text.strip().lower()
    out = []
    for ch in text:
        if ch in ' -_' or unicodedata.category(ch)[0] in 'LN':
            out.append('-' if ch == ' ' else ch)
    return ''.join(out)


def anchors_of(path, cache):
    if path in cache:
        return cache[path]
    anchors = set()
    counts = {}
    lines = read_lines(path)
    prose = list(prose_lines(lines))
    in_prose = {n for n, _ in prose}
    headings = []
    for n, line in prose:
        m = ATX_HEADING.match(line)
        if m:
            headings.append(m.group(2))
        elif (SETEXT_UNDERLINE.match(line) and n - 1 in in_prose and lines[n - 2].strip()
              and not ATX_HEADING.match(lines[n - 2]) and not lines[n - 2].lstrip().startswith('|')
              and not SETEXT_UNDERLINE.match(lines[n - 2])):
            headings.append(lines[n - 2].strip())
        for m in EXPLICIT_ID.finditer(line):
            anchors.add(m.group(1))
    for h in headings:
        slug = heading_text_to_slug(h)
        k = counts.get(slug, 0)
        counts[slug] = k + 1
        anchors.add(slug if k == 0 else '%s-%d' % (slug, k))
    cache[path] = anchors
    return anchors


def check_link(root, md, n, target, problems, anchor_cache):
    """Checks one link target; returns True when it was a checked (relative) link."""
    if target.startswith('<') and target.endswith('>'):
        target = target[1:-1]
    if not target:
        problems.append('%s:%d: empty link target' % (md, n))
        return True
    m = SCHEME.match(target)
    if m:
        if m.group(1).lower() in IGNORED_SCHEMES:
            return False
        problems.append('%s:%d: link with scheme %s: (only relative links, http(s) and mailto): %s'
                        % (md, n, m.group(1), target))
        return True
    path, _, anchor = target.partition('#')
    path = urllib.parse.unquote(path)
    anchor = urllib.parse.unquote(anchor)
    if path.startswith('/'):
        problems.append('%s:%d: absolute link (not relative to the file): %s' % (md, n, target))
        return True
    dest = os.path.normpath(os.path.join(os.path.dirname(md), path)) if path else md
    if outside(root, dest):
        problems.append('%s:%d: link leaves the repository: %s' % (md, n, target))
        return True
    if not os.path.exists(dest):
        problems.append('%s:%d: link to a missing file: %s' % (md, n, target))
        return True
    if anchor and dest.endswith('.md') and os.path.isfile(dest):
        if anchor not in anchors_of(dest, anchor_cache):
            problems.append('%s:%d: no heading for anchor #%s in %s: %s'
                            % (md, n, anchor, os.path.relpath(dest, root), target))
    return True


def outside(root, path):
    """Whether `path` (absolute) lies outside the folder `root`."""
    real_root = os.path.realpath(root)
    return os.path.commonpath([real_root, os.path.realpath(path)]) != real_root


def check_paths(root, md, lines, problems):
    """Rule 1: paths in the text that leave the repository."""
    rel = os.path.relpath(md, root)
    neighbours = os.path.join(os.path.dirname(os.path.realpath(root)), '')
    for n, line in enumerate(lines, 1):
        if neighbours in line:
            problems.append('%s:%d: absolute path next to the repository (%s...): %s'
                            % (rel, n, neighbours, line.strip()))
    for n, line in prose_lines(lines):
        for m in RELATIVE_PATH.finditer(CODE_SPAN.sub('', line)):
            dest = os.path.join(os.path.dirname(md), m.group(1).partition('#')[0])
            if outside(root, dest):
                problems.append('%s:%d: path leaves the repository: %s' % (rel, n, m.group(1)))
            elif not os.path.exists(dest):
                problems.append('%s:%d: path to a missing file: %s' % (rel, n, m.group(1)))


def check(root):
    """Returns (problems, files checked, links checked)."""
    problems = []
    anchor_cache = {}
    files = 0
    links = 0
    for md in markdown_files(root):
        files += 1
        lines = read_lines(md)
        check_paths(root, md, lines, problems)
        for first, block in paragraphs(lines):
            # Code spans are not links, but a link's text may be one: blank their content
            # (keeping the line breaks, for the line numbers).
            text = CODE_SPAN.sub(
                lambda m: m.group(1) + re.sub(r'[^\n]', 'x', m.group(2)) + m.group(1), block)
            found = [(m.start(), m.group(2)) for m in INLINE_LINK.finditer(text)]
            found += [(m.start(2), m.group(2)) for m in REFERENCE_DEF.finditer(text)]
            for offset, t in sorted(found):
                n = first + text.count('\n', 0, offset)
                if check_link(root, md, n, t, problems, anchor_cache):
                    links += 1
    root_prefix = os.path.join(root, '')
    problems = [p[len(root_prefix):] if p.startswith(root_prefix) else p for p in problems]
    return problems, files, links


# --------------------------------------------------------------------------- self-test

SELF_TEST_CASES = [
    # (name, file contents, expected fragment of the problem, or None when it must pass)
    ('good', '# Title\n\n## Two words: here\n\n[a](other.md) [b](other.md#the-other-heading)\n'
             '[c](#two-words-here) [d](sub/) [e](https://example.com/x) [f](mailto:a@b.c)\n'
             '```\n[not a link](missing.md)\n```\n`[not a link](missing.md)` [`code`](other.md)\n'
             '## Title\n[g](#title-1)\n', None),
    ('missing file', 'text\n[x](missing.md)\n', 'case.md:2: link to a missing file: missing.md'),
    ('missing anchor', '[x](other.md#nope)\n', 'no heading for anchor #nope'),
    ('missing own anchor', '# A\n[x](#b)\n', 'no heading for anchor #b'),
    ('outside the repository', '[x](../outside.md)\n', 'link leaves the repository'),
    ('absolute', '[x](/etc/passwd)\n', 'absolute link'),
    ('relative path out', 'see ../notes/a.txt\n', 'path leaves the repository: ../notes/a.txt'),
    ('relative path in', 'see sub/../other.md and ../repo/other.md\n', None),
    ('relative path to nothing', 'see ../repo/nothing.md\n', 'path to a missing file'),
    ('path next to the repository', '```\ncat {neighbours}x\n```\n',
     'absolute path next to the repository'),
    ('reference definition', '[x][y]\n\n[y]: gone.md\n', 'link to a missing file: gone.md'),
    ('image', '![x](img/none.png)\n', 'link to a missing file: img/none.png'),
    ('link text over two lines', 'one\n\ntwo [a `wrapped\ncode` link\ntext](gone.md#x)\n',
     'case.md:3: link to a missing file: gone.md#x'),
]


def self_test():
    failures = []
    for name, text, expected in SELF_TEST_CASES:
        tmp = tempfile.mkdtemp(prefix='check_docs_selftest.')
        try:
            repo = os.path.join(tmp, 'repo')
            os.makedirs(os.path.join(repo, 'sub'))
            os.makedirs(os.path.join(repo, 'build', 'x'))
            with open(os.path.join(repo, 'other.md'), 'w', encoding='utf-8') as f:
                f.write('# The other heading\n')
            # Ignored folders: a bad link there must not count.
            with open(os.path.join(repo, 'build', 'x', 'bad.md'), 'w', encoding='utf-8') as f:
                f.write('[x](nowhere.md) ../../../elsewhere\n')
            with open(os.path.join(repo, 'case.md'), 'w', encoding='utf-8') as f:
                f.write(text.replace('{neighbours}', os.path.join(os.path.realpath(tmp), '')))
            problems, _, links = check(repo)
            case_problems = [p for p in problems if p.startswith('case.md:')]
            other = [p for p in problems if not p.startswith('case.md:')]
            if other:
                failures.append('%s: unexpected problems elsewhere: %s' % (name, other))
            if expected is None:
                if case_problems:
                    failures.append('%s: should pass, got %s' % (name, case_problems))
                if name == 'good' and links < 6:
                    failures.append('%s: only %d links counted' % (name, links))
            else:
                if not any(expected in p for p in case_problems):
                    failures.append('%s: expected a problem with %r, got %s'
                                    % (name, expected, case_problems))
        finally:
            shutil.rmtree(tmp)
    for f in failures:
        print('check_docs self-test: FAILED ' + f, file=sys.stderr)
    if failures:
        return 1
    print('check_docs self-test: %d cases passed (bad links, anchors and paths are caught)'
          % len(SELF_TEST_CASES))
    return 0


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--root', default=os.path.dirname(os.path.dirname(here)),
                    help='repository root (default: two folders above this script)')
    ap.add_argument('--self-test', action='store_true',
                    help='check the checker on made-up files instead')
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    root = os.path.abspath(args.root)
    if not os.path.isdir(root):
        print('check_docs: no such folder: %s' % root, file=sys.stderr)
        return 2
    problems, files, links = check(root)
    for p in problems:
        print(p, file=sys.stderr)
    print('check_docs: %d markdown files, %d relative links checked, %d problems'
          % (files, links, len(problems)))
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
