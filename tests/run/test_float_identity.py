"""The machine's floating-point identity a manifest records: the CPU, the instruction-set flags MuJoCo, libm and
the BLAS dispatch on, the BLAS, the C library; short, deterministic, and different where the rows may differ."""

from __future__ import annotations

import pytest

from pih.run.provenance import float_identity

XEON = """processor	: 0
vendor_id	: GenuineIntel
cpu family	: 6
model		: 85
model name	: Intel(R) Xeon(R) Platinum 8259CL CPU @ 2.50GHz
flags		: fpu vme sse sse2 ssse3 fma cx16 sse4_1 sse4_2 avx f16c rdrand bmi1 avx2 bmi2 avx512f avx512dq avx512cd \
avx512bw avx512vl avx512_vnni aes

processor	: 1
vendor_id	: GenuineIntel
model name	: something else entirely
"""


def test_the_first_processor_names_the_cpu_and_its_relevant_flags() -> None:
    identity = float_identity(XEON)
    assert identity["cpu"] == "GenuineIntel family 6 model 85 Intel(R) Xeon(R) Platinum 8259CL CPU @ 2.50GHz"
    assert identity["flags"] == ["avx", "avx2", "avx512_vnni", "avx512bw", "avx512cd", "avx512dq", "avx512f",
                                 "avx512vl", "bmi2", "f16c", "fma", "sse4_1", "sse4_2"]  # fmt: skip
    assert len(identity["hash"]) == 16 and identity["machine"]
    assert float_identity(XEON) == identity  # deterministic


def test_another_instruction_set_is_another_identity() -> None:
    without_avx512 = XEON.replace(" avx512f avx512dq avx512cd avx512bw avx512vl avx512_vnni", "")
    no_fma = XEON.replace(" fma ", " ")
    hashes = {float_identity(text)["hash"] for text in (XEON, without_avx512, no_fma, "")}
    assert len(hashes) == 4
    assert float_identity("")["cpu"] is None and float_identity("")["flags"] == []  # not Linux: the machine only


def test_this_machine_has_an_identity_with_its_blas() -> None:
    identity = float_identity()
    assert identity["blas"]  # numpy's BLAS (and the kernel OpenBLAS chose here, where threadpoolctl can say)
    assert identity == float_identity()


def test_a_setting_that_overrides_the_dispatch_is_part_of_it(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("GLIBC_TUNABLES", "OPENBLAS_CORETYPE"):
        monkeypatch.delenv(name, raising=False)
    plain = float_identity(XEON)
    assert "environment" not in plain
    monkeypatch.setenv("GLIBC_TUNABLES", "glibc.cpu.hwcaps=-AVX2,-FMA")  # libm then takes its SSE2 paths
    tuned = float_identity(XEON)
    assert tuned["environment"] == {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"}
    assert tuned["hash"] != plain["hash"]
