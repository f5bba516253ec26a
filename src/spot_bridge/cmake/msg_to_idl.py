#!/usr/bin/env python3
"""ROS 2 .msg -> IDL with Debian's rosidl tools, made digestible for fastddsgen 2.3.

usage: msg_to_idl.py OUT_IDL_ROOT PKG MSG_FILE...

Runs `rosidl translate --to idl` (rosidl_adapter) into OUT_IDL_ROOT/PKG/msg/, then rewrites two
constructs fastddsgen 2.3 rejects:
  * the per-file array typedefs (`typedef double double__36[36];` in both PoseWithCovariance.idl
    and TwistWithCovariance.idl: "'double' was redefined" once both are included) become plain
    array members (`double covariance[36];`), which is the same CDR;
  * every file gets an include guard (rosidl's IDL has none; fastddsgen runs cpp over the
    includes, so a type included twice is "already defined");
  * the @verbatim comment annotations (escaped quotes break its lexer) are dropped; the .msg text
    itself, comments included, is what the MCAP schema carries.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile


def fix(text):
    typedefs = {}
    out = []
    for line in text.splitlines():
        m = re.match(r'\s*typedef\s+([\w:]+)\s+(\w+)\[(\d+)\];\s*$', line)
        if m:
            typedefs[m.group(2)] = (m.group(1), m.group(3))
            continue
        out.append(line)
    text = '\n'.join(out) + '\n'
    for alias, (base, n) in typedefs.items():
        text = re.sub(r'\b%s\s+(\w+);' % re.escape(alias), r'%s \1[%s];' % (base, n), text)
    # @verbatim (language="comment", text= "..." "..." ) spans lines up to the closing ')'.
    text = re.sub(r'@verbatim\s*\((?:[^()"]|"(?:[^"\\]|\\.)*")*\)', '', text, flags=re.S)
    return text


def main():
    if len(sys.argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    out_root, pkg, files = sys.argv[1], sys.argv[2], sys.argv[3:]
    out_dir = os.path.join(out_root, pkg)
    # rosidl names an interface pkg/msg/Type after its path: the files are staged under msg/.
    with tempfile.TemporaryDirectory() as tmp:
        os.mkdir(os.path.join(tmp, 'msg'))
        for f in files:
            shutil.copy(f, os.path.join(tmp, 'msg', os.path.basename(f)))
        subprocess.run(['rosidl', 'translate', '--to', 'idl', '-o', out_dir, pkg] +
                       ['%s:msg/%s' % (tmp, os.path.basename(f)) for f in files],
                       check=True, stdout=subprocess.DEVNULL)
    for f in files:
        idl = os.path.join(out_dir, 'msg', os.path.splitext(os.path.basename(f))[0] + '.idl')
        with open(idl) as fh:
            text = fh.read()
        guard = '%s__MSG__%s__IDL_' % (pkg.upper(), os.path.splitext(os.path.basename(f))[0].upper())
        with open(idl, 'w') as fh:
            fh.write('#ifndef %s\n#define %s\n%s#endif\n' % (guard, guard, fix(text)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
