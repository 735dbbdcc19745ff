"""JUnit XML of `pih check`'s results: one test suite per campaign, one test case per expectation, so GitLab,
GitHub Actions and Jenkins list each check and its failure natively. A case's text holds the value, what was
expected, the smallest change the check detects at this size where it says, and why it failed."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from itertools import groupby

from pih.report.expectations import CheckResult


def junit_xml(results: list[CheckResult]) -> str:
    """The results as a `<testsuites>` document (UTF-8, with an XML declaration)."""
    root = ET.Element("testsuites", name="pih check", tests=str(len(results)),
                      failures=str(sum(not r.passed for r in results)))  # fmt: skip
    for campaign, group in groupby(results, key=lambda r: r.campaign):
        cases = list(group)
        suite = ET.SubElement(root, "testsuite", name=campaign, tests=str(len(cases)),
                              failures=str(sum(not r.passed for r in cases)), errors="0", skipped="0")  # fmt: skip
        for result in cases:
            case = ET.SubElement(suite, "testcase", classname=f"pih.check.{campaign}", name=result.name)
            text = f"value: {result.value}\nexpected: {result.expected}"
            text += f"\ndetects: {result.detects}" if result.detects else ""
            text += f"\n{result.detail}" if result.detail else ""
            if result.passed:
                ET.SubElement(case, "system-out").text = text
            else:
                failure = ET.SubElement(case, "failure", message=f"{result.value}; expected {result.expected}")
                failure.text = text
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"
