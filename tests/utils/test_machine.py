"""The machine named next to a figure."""

from legged_gym.utils.machine import cpu_model

ZEN4 = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 25\nmodel\t\t: 17\nmodel name\t: AMD EPYC 9R14\n" \
       "flags\t\t: fpu sse2 avx2 avx512f avx512_bf16\n\nprocessor\t: 1\nmodel name\t: another\n"


def test_the_cpu_is_named_with_family_model_and_its_widest_vector_unit():
    assert cpu_model(ZEN4) == "AMD EPYC 9R14 (family 25 model 17, avx512f)"
    assert cpu_model("model name\t: Old\nflags\t: sse2\n") == "Old (family ? model ?, no avx2)"
