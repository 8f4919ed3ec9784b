#!/usr/bin/env python3
"""Lists functions over 100 lines or with more than 6 parameters (docs/results.md, "Code structure
and the test suite"). Strips comments and strings, matches braces, counts a definition's top-level
parameters. Usage: python3 app/tools/function_sizes.py $(git ls-files "*.cpp" "*.hpp")"""
import re
import sys
def strip(src):
    # remove comments and strings
    src=re.sub(r'//[^\n]*','',src)
    src=re.sub(r'/\*.*?\*/',lambda m:'\n'*m.group(0).count('\n'),src,flags=re.S)
    src=re.sub(r'R"\((.*?)\)"',lambda m:'""'+'\n'*m.group(0).count('\n'),src,flags=re.S)
    src=re.sub(r'"(\\.|[^"\\\n])*"','""',src)
    src=re.sub(r"'(\\.|[^'\\\n])'","''",src)
    return src
def params(sig):
    # outermost parens of the function declarator: find last top-level (...) before '{'
    depth=0;end=None;start=None
    for i in range(len(sig)-1,-1,-1):
        c=sig[i]
        if c==')':
            if depth==0 and end is None: end=i
            depth+=1
        elif c=='(':
            depth-=1
            if depth==0 and end is not None: start=i;break
    if start is None: return None,None
    inner=sig[start+1:end]
    name=re.findall(r'([\w:~]+)\s*$',sig[:start])
    if not inner.strip() or inner.strip()=='void': return 0,(name[0] if name else '?')
    d=0;n=1
    for c in inner:
        if c in '(<[{': d+=1
        elif c in ')>]}': d-=1
        elif c==',' and d==0: n+=1
    return n,(name[0] if name else '?')
out=[]
for f in sys.argv[1:]:
    s=strip(open(f).read())
    lines=s.split('\n')
    # scan chars tracking brace stack with kinds
    stack=[];stmt_start=0;i=0;text=s
    pos_line=[0]
    for ch in text:
        pos_line.append(pos_line[-1]+(ch=='\n'))
    last=0
    for i,ch in enumerate(text):
        if ch=='{':
            head=text[last:i]
            kind='block'
            h=head.strip()
            if re.search(r'\bnamespace\b[^;{}]*$',h) or re.search(r'extern\s+"C"\s*$',h): kind='ns'
            elif re.search(r'\b(class|struct|union|enum)\b[^;{}()]*$',h): kind='class'
            elif all(k in ('ns','class') for k in stack) and re.search(r'\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>,\s]+)?\s*$',h) and not re.search(r'\b(if|for|while|switch|catch)\s*\(',h.split('\n')[-1]) and '=' not in h.split('(')[0]:
                kind=('fn',i,h)
            elif all(k in ('ns','class') for k in stack) and re.search(r'\)\s*:\s*',h):  # ctor init list
                kind=('fn',i,h)
            stack.append(kind); last=i+1
        elif ch=='}':
            k=stack.pop() if stack else None
            if isinstance(k,tuple):
                _,start,h=k
                n,name=params(h.split(')')[0]+')' if re.search(r'\)\s*:\s*',h) and False else h)
                length=pos_line[i]-pos_line[start]+1
                out.append((f,pos_line[start]+1,name,n,length))
            last=i+1
        elif ch==';':
            last=i+1
for f,l,name,n,length in out:
    if (n is not None and n>6) or length>100:
        print(f"{f}:{l}: {name} params={n} lines={length}")
