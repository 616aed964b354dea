#!/usr/bin/env python3
"""Checks the relative links of the repository's markdown: every [text](target) and
![alt](target) in README.md and docs/**/*.md whose target is not a URL must name a file
or folder that exists, and a #fragment on a markdown target (or on the file itself) must
be one of that file's heading anchors, as GitHub makes them: the heading's text without
markup, lower case, every character that is not a letter, digit, space, hyphen or
underscore dropped, spaces turned into hyphens, and a repeated anchor suffixed -1, -2, ...

Links inside fenced or indented code blocks and inside `code spans` are not links.

usage: tools/check_doc_links.py [ROOT] [FILE...]   (exit 1 and one line per broken link)
       tools/check_doc_links.py --self-test         (the checker against known cases)
"""
import os
import re
import sys
import tempfile
import urllib.parse

LINK = re.compile(r'!?\[((?:[^\[\]]|\[[^\[\]]*\])*)\]\(\s*<?([^()\s<>]*)>?(?:\s+"[^"]*")?\s*\)')
HEADING = re.compile(r'^ {0,3}(#{1,6})(?:[ \t]+(.*?))?(?:[ \t]+#+)?[ \t]*$')
FENCE = re.compile(r'^ {0,3}(`{3,}|~{3,})')


def prose_lines(text):
    """The file's lines with code blocks blanked (kept as empty lines, so numbers hold)."""
    out, fence, prev_blank, in_indented = [], None, True, False
    for line in text.split('\n'):
        m = FENCE.match(line)
        if fence:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            out.append('')
            continue
        if m:
            fence = m.group(1)
            out.append('')
            continue
        indented = line.startswith('    ') or line.startswith('\t')
        if indented and (prev_blank or in_indented):
            in_indented = True
            out.append('')
            continue
        in_indented = False
        prev_blank = line.strip() == ''
        out.append(line)
    return out


def strip_code_spans(line):
    return re.sub(r'(`+)(.+?)\1', lambda m: ' ' * len(m.group(0)), line)


def slug(heading_text):
    text = re.sub(r'!?\[([^\]]*)\]\([^)]*\)', r'\1', heading_text)  # links: their text
    text = text.replace('`', '').replace('*', '')
    text = re.sub(r'<[^>]+>', '', text)  # inline html
    text = text.strip().lower()
    kept = ''.join(c for c in text if c.isalnum() or c in ' -_')
    return kept.replace(' ', '-')


def anchors(path, cache={}):
    if path not in cache:
        with open(path, encoding='utf-8') as f:
            lines = prose_lines(f.read())
        seen, result = {}, set()
        for line in lines:
            m = HEADING.match(line)
            if not m:
                continue
            base = slug(m.group(2) or '')
            n = seen.get(base, 0)
            seen[base] = n + 1
            result.add(base if n == 0 else f'{base}-{n}')
        cache[path] = result
    return cache[path]


def check_file(path, root):
    """Yields 'file:line: message' for each broken link of one markdown file."""
    with open(path, encoding='utf-8') as f:
        lines = prose_lines(f.read())
    # a link's text may run over a line break: search the prose as one string, with the
    # offset of every line's start to name the line
    text = '\n'.join(strip_code_spans(l) for l in lines)
    starts = [0]
    for l in lines:
        starts.append(starts[-1] + len(l) + 1)
    rel = os.path.relpath(path, root)
    for m in LINK.finditer(text):
        target = m.group(2)
        if not target or re.match(r'^[a-zA-Z][a-zA-Z0-9+.-]*:', target):  # URL, mailto:
            continue
        line_no = next(i for i, s in enumerate(starts) if s > m.start())
        where = f'{rel}:{line_no}'
        file_part, _, fragment = target.partition('#')
        file_part = urllib.parse.unquote(file_part)
        dest = path if not file_part else os.path.normpath(
            os.path.join(os.path.dirname(path), file_part))
        if not os.path.exists(dest):
            yield f'{where}: {target}: no file {os.path.relpath(dest, root)}'
            continue
        if fragment and dest.endswith('.md') and os.path.isfile(dest):
            if urllib.parse.unquote(fragment).lower() not in anchors(dest):
                yield f'{where}: {target}: no heading with anchor #{fragment} in {os.path.relpath(dest, root)}'


def markdown_files(root):
    files = [os.path.join(root, 'README.md')]
    for d, _, names in os.walk(os.path.join(root, 'docs')):
        files += [os.path.join(d, n) for n in names if n.endswith('.md')]
    return sorted(f for f in files if os.path.isfile(f))


def run(root, files):
    errors = [e for f in files for e in check_file(f, root)]
    for e in errors:
        print(e)
    return errors


def self_test():
    cases = {
        'README.md': '# Top\n\nsee [guide](docs/guide.md#why-n--8000-costs-more-than-n--2000) and\n'
                     '[missing](docs/gone.md), [bad anchor](docs/guide.md#nowhere),\n'
                     '[second](docs/guide.md#notes-1), [third](docs/guide.md#notes-2),\n'
                     '[a link over a\nline break](docs/guide.md#no-such-heading).\n\n'
                     '    [in an indented block](nothing.md)\n\n'
                     '```\n[in a fence](nothing.md)\n```\n\n'
                     '`[in a code span](nothing.md)` and [web](https://example.org/x.md#y)\n',
        'docs/guide.md': '# Guide\n\n## Why N = 8000 costs more than N = 2000\n\n### Notes\n\n'
                         '### Notes\n\n## (c) scenes/settling-bed.json `code`\n\n'
                         '[self](#c-scenessettling-bedjson-code) [up](../README.md#top)\n'
                         '![figure](figures/none.png) [folder](.)\n',
    }
    expected = {
        'README.md:4: docs/gone.md: no file docs/gone.md',
        'README.md:4: docs/guide.md#nowhere: no heading with anchor #nowhere in docs/guide.md',
        'README.md:5: docs/guide.md#notes-2: no heading with anchor #notes-2 in docs/guide.md',
        'README.md:6: docs/guide.md#no-such-heading: no heading with anchor #no-such-heading '
        'in docs/guide.md',
        'docs/guide.md:12: figures/none.png: no file docs/figures/none.png',
    }
    with tempfile.TemporaryDirectory() as root:
        for name, text in cases.items():
            os.makedirs(os.path.dirname(os.path.join(root, name)), exist_ok=True)
            with open(os.path.join(root, name), 'w', encoding='utf-8') as f:
                f.write(text)
        got = set(run(root, markdown_files(root)))
    if got != expected:
        print('self-test failed')
        for e in sorted(expected - got):
            print('  not reported:', e)
        for e in sorted(got - expected):
            print('  reported wrongly:', e)
        return 1
    print(f'self-test passed ({len(expected)} broken links found, none wrongly)')
    return 0


def main(argv):
    if argv[1:] == ['--self-test']:
        return self_test()
    root = os.path.abspath(argv[1] if len(argv) > 1 else '.')
    files = [os.path.abspath(f) for f in argv[2:]] or markdown_files(root)
    errors = run(root, files)
    print(f'{len(files)} files, {len(errors)} broken links' if errors else
          f'{len(files)} files, every relative link and anchor resolves')
    return 1 if errors else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
