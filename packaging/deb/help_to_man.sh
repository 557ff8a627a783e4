#!/bin/sh
# SPDX-License-Identifier: MIT
# A manual page from a program's --help, so the page never lists a flag the program lacks:
#   help_to_man.sh PROGRAM VERSION OUT.1.gz
# NAME is --help's first line, SYNOPSIS its usage line, OPTIONS the rest verbatim; compressed
# with gzip -9n as Debian wants.
set -eu
prog=$1 version=$2 out=$3
name=$(basename "$prog")
help=$("$prog" --help)
# roff: a backslash is \e, and a line starting with . or ' would be a request.
escape() { sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"; }
summary=$(printf '%s\n' "$help" | sed -n 1p | sed "s/^$name: //" | escape)
usage=$(printf '%s\n' "$help" | sed -n 's/^Usage: [^ ]*/'"$name"'/p' | escape)
options=$(printf '%s\n' "$help" | sed '1,/^Usage: /d' | escape)
title=$(printf '%s' "$name" | tr '[:lower:]' '[:upper:]')
{
  printf '.TH %s 1 "" "sketchmo %s" "sketchmo"\n' "$title" "$version"
  printf '.SH NAME\n%s \\- %s\n' "$name" "$summary"
  printf '.SH SYNOPSIS\n.nf\n%s\n.fi\n' "$usage"
  printf '.SH OPTIONS\n.nf\n%s\n.fi\n' "$options"
  printf '.SH SEE ALSO\nThe operator guide, /usr/share/doc/sketchmo/OPERATING.md.\n'
} | gzip -9n >"$out.tmp"
mv "$out.tmp" "$out"
