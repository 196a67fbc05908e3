"""Validate JUnit XML files against tools/interop/junit.xsd and check that
the counts add up (tests = test cases, failures = failure elements).
With --expect-invalid every file given must be rejected (proves the
validator can fail)."""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import xmlschema

SCHEMA = xmlschema.XMLSchema(str(Path(__file__).with_name("junit.xsd")))


def problems(path):
    try:
        SCHEMA.validate(path)
    except xmlschema.XMLSchemaException as e:
        return [f"schema: {str(e).splitlines()[0]}"]
    root = ET.parse(path).getroot()
    out = []
    cases = root.findall(".//testcase")
    failures = root.findall(".//testcase/failure")
    if int(root.get("tests", -1)) != len(cases):
        out.append(f"tests={root.get('tests')} but {len(cases)} test cases")
    if int(root.get("failures", -1)) != len(failures):
        out.append(f"failures={root.get('failures')} but {len(failures)} failure elements")
    for suite in root.findall("testsuite"):
        if int(suite.get("tests")) != len(suite.findall("testcase")):
            out.append(f"suite {suite.get('name')}: tests attribute does not match")
    return out


def main(argv):
    expect_invalid = argv[:1] == ["--expect-invalid"]
    files = argv[1:] if expect_invalid else argv
    bad = 0
    for f in files:
        p = problems(f)
        if expect_invalid:
            if not p:
                print(f"FAIL {f}: accepted, but it is invalid")
                bad += 1
            else:
                print(f"ok   {f} rejected: {p[0]}")
        else:
            for line in p:
                print(f"FAIL {f}: {line}")
            bad += len(p)
            if not p:
                print(f"ok   {f}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
