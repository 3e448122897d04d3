"""Whether bf16 mixed precision pays on the device at hand.

bf16 autocast doubles the CPU learner's speed where oneDNN has bf16 kernels
(AVX-512 or AMX CPUs), and slows it by two orders of magnitude where it has
none: on a 2-core AVX2 AMD EPYC a 24576x512 @ 512x256 product takes 5.4 s in
bf16 against 62 ms in fp32. So the config's switch asks for bf16, and the
device decides whether it is used.
"""

import torch


def native_bf16(device) -> bool:
    device = torch.device(device)
    if device.type == "cuda":
        return torch.cuda.is_bf16_supported(including_emulation=False)
    return device.type == "cpu" and torch.ops.mkldnn._is_mkldnn_bf16_supported()


def resolve_mixed_precision(requested: bool, device) -> bool:
    """bf16 where it was asked for and the device computes it natively; fp32 otherwise, said once."""
    if requested and not native_bf16(device):
        device = torch.device(device)
        which = f"this CPU ({torch.backends.cpu.get_cpu_capability()})" if device.type == "cpu" else str(device)
        print(f"Mixed precision off: {which} has no native bf16, and fp32 is far faster there.")
        return False
    return requested
