#!/bin/sh
# Writes one man page with help2man from magadcs's own help text (man/CMakeLists.txt):
#   make_page.sh HELP2MAN MAGADCS VERSION SUB OUT "SUB1 SUB2 ..."
# SUB "-" is the page of magadcs itself (magadcs.1, from `magadcs --help`); any other SUB the page
# of `magadcs SUB` (magadcs-SUB.1, from `magadcs SUB --help`). NAME gives the first line of the
# help (the command's description); SEE ALSO names magadcs(1) and the other subcommands' pages;
# the subcommands of a subcommand (analyze gg-stability, ...) get a subsection each.
set -eu
help2man=$1; bin=$2; version=$3; sub=$4; out=$5; subs=$6
if [ "$sub" = - ]; then
  page=magadcs; help_option=--help
else
  page=magadcs-$sub; help_option="$sub --help"
fi
# shellcheck disable=SC2086 # "SUB --help" is two arguments
desc=$("$bin" $help_option | sed -n '1{s/^magadcs: //;p;}')
[ -n "$desc" ] || { echo "make_page.sh: '$bin $help_option' printed no description" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
{
  echo '[SEE ALSO]'
  sep=''
  [ "$sub" = - ] || { printf '.BR magadcs (1)'; sep=','; }
  for s in $subs; do
    [ "$s" = "$sub" ] && continue
    printf '%s\n.BR magadcs\\-%s (1)' "$sep" "$s"
    sep=','
  done
  echo
} >"$tmp/include"
# A subcommand with subcommands of its own (analyze): each one's description and options, made
# by help2man from its --help too, as a subsection of SUBCOMMANDS.
if [ "$sub" != - ]; then
  # shellcheck disable=SC2086
  nested=$("$bin" $help_option | sed -n '/^Subcommands:$/,/^$/{s/^  \([^ ][^ ]*\).*/\1/p;}')
  if [ -n "$nested" ]; then
    echo '[SUBCOMMANDS]' >>"$tmp/include"
    for n in $nested; do
      "$help2man" --no-info --version-string="$page-$n $version" --help-option="$sub $n --help" \
        --output="$tmp/nested" "$bin"
      {
        printf '.SS "magadcs %s %s"\n' "$sub" "$n"
        sed -n '/^\.SH DESCRIPTION$/,/^\.SH OPTIONS$/{/^\.SH/d;p;}' "$tmp/nested"
        sed -n '/^\.SH OPTIONS$/,/^\.SH/{/^\.SH/d;p;}' "$tmp/nested"
      } >>"$tmp/include"
    done
  fi
fi
"$help2man" --no-info --section=1 --manual="magadcs manual" --source="magadcs $version" \
  --name="$desc" --version-string="$page $version" --help-option="$help_option" \
  --include="$tmp/include" --output="$tmp/page" "$bin"
# no hyphenation: an option or page name broken at a line end is no longer the one to type
sed '/^\.TH /a\
.nh' "$tmp/page" >"$tmp/page.nh"
mv "$tmp/page.nh" "$out"
