#!/usr/bin/python3
"""A man page against the help text it was made from (man/CMakeLists.txt):
    man_test.py MAGADCS MAN_DIR SUB        (SUB "-" for magadcs.1 itself)
The page rendered by `man -l` (MANWIDTH=200; groff -man where man is absent) must show the same
set of options as `magadcs SUB --help` (every --long and -s token, anywhere in the text; with
those of `magadcs SUB NESTED --help` where SUB has subcommands of its own, as analyze), its
NAME must give the help's first line and its DESCRIPTION the help's description (the text
before "Usage:"). Before that the check is run on a copy of the rendering with one option line
taken out and must fail there: a comparison that cannot fail checks nothing.
Exit 0: agree; 1: differ (what differs is printed); 77: the page was not built (no help2man)."""
import os
import re
import shutil
import subprocess
import sys

# an option token: --long or -s, not inside a word (magadcs-field, 2-D, -80.42 are not options)
OPTION = re.compile(r"(?<![\w\-])(--[A-Za-z0-9][\w\-]*|-[A-Za-z])(?![\w\-])")


def options(text):
    return set(OPTION.findall(text))


def squash(text):
    return " ".join(text.split())


def render(page):
    env = dict(os.environ, MANWIDTH="200", MANPAGER="cat", PAGER="cat", LC_ALL="C", LANG="C")
    env.pop("MAN_KEEP_FORMATTING", None)
    if shutil.which("man"):
        cmd = ["man", "-l", page]
    else:
        cmd = ["groff", "-man", "-Tascii", "-rLL=200n", "-P", "-bcou", page]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
    out = re.sub(r".\x08", "", out)  # overstrike bold and underline, where a formatter kept them
    return out.replace("\u2010", "-").replace("\u2212", "-")


def sections(rendered):
    """{heading: body} of a rendered page: headings start in column 0, bodies are indented."""
    out, name = {}, None
    for line in rendered.splitlines()[1:-1]:  # the first and last lines are header and footer
        if line and not line[0].isspace():
            name = line.strip()
            out[name] = []
        elif name is not None:
            out[name].append(line)
    return {k: "\n".join(v) for k, v in out.items()}


def compare(help_text, rendered, want_name):
    """The differences between a page and its help, as a list of messages (empty: they agree)."""
    errors = []
    h, p = options(help_text), options(rendered)
    if h != p:
        errors.append("options only in --help: %s; only in the page: %s" % (sorted(h - p), sorted(p - h)))
    sec = sections(rendered)
    description = squash(help_text.split("\nUsage:")[0])
    name = squash(sec.get("NAME", ""))
    if name != want_name:
        errors.append("NAME is '%s', want '%s'" % (name, want_name))
    page_description = squash(sec.get("DESCRIPTION", ""))
    if not page_description.startswith(description):
        errors.append("DESCRIPTION '%s...' does not begin with the help's description '%s'"
                      % (page_description[: len(description) + 20], description))
    return errors


def main():
    binary, man_dir, sub = sys.argv[1:4]
    page_name = "magadcs" if sub == "-" else "magadcs-" + sub
    page = os.path.join(man_dir, page_name + ".1")
    if not os.path.exists(page):
        print("SKIP: %s was not built (help2man absent?)" % page)
        return 77
    args = [binary, "--help"] if sub == "-" else [binary, sub, "--help"]
    help_text = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    first = help_text.splitlines()[0]
    # a subcommand's own subcommands (analyze gg-stability, ...) have a subsection each: their
    # options are the page's too
    if sub != "-" and "\nSubcommands:\n" in help_text:
        listed = help_text.split("\nSubcommands:\n")[1].split("\n\n")[0]
        for nested in re.findall(r"^  (\S+)", listed, re.M):
            help_text += "\n" + subprocess.run([binary, sub, nested, "--help"], capture_output=True, text=True,
                                               check=True).stdout
    rendered = render(page)
    if sub == "-":
        first = first[len("magadcs: "):] if first.startswith("magadcs: ") else first
    want_name = "%s - %s" % (page_name, first)

    # the negative control: the page without a line that alone shows some option must not pass
    lines = rendered.splitlines()
    k = next((i for i, l in enumerate(lines) if options(l) - options("\n".join(lines[:i] + lines[i + 1:]))), None)
    if k is None:
        print("FAIL %s: no option of the rendered page is shown on one line only" % page_name)
        return 1
    if not compare(help_text, "\n".join(lines[:k] + lines[k + 1:]), want_name):
        print("FAIL %s: the check passes the page without its line '%s'" % (page_name, lines[k].strip()))
        return 1

    errors = compare(help_text, rendered, want_name)
    for e in errors:
        print("FAIL %s: %s" % (page_name, e))
    if errors:
        return 1
    print("%s: %d options, NAME and DESCRIPTION as in --help" % (page_name, len(options(help_text))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
