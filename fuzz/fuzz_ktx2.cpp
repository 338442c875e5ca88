// libFuzzer harness: vitrine::readKtx2 (ktx2.h) on one file. An accepted file must hold a complete mip
// chain: level i is max(1, w0 >> i) x max(1, h0 >> i), every level the same channels and sample type,
// and as many bytes as it claims.
#include "fuzz_support.h"

#include "vitrine/ktx2.h"

#include <algorithm>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
    using namespace vitrine;
    const auto path = fuzz::writeScratch("input.ktx2", data, size);
    auto k = readKtx2(path);
    fuzz::checkResult(k, path.string());
    if (!k) return 0;
    if (k->levels.empty()) fuzz::contractBroken("KTX2 accepted with no levels");
    const ImageData& base = k->levels[0];
    for (size_t i = 0; i < k->levels.size(); ++i) {
        const ImageData& l = k->levels[i];
        if (l.width != std::max(1, base.width >> i) || l.height != std::max(1, base.height >> i) || l.channels != base.channels ||
            l.type != base.type || l.bytes.size() != l.sampleCount() * bytesPerSample(l.type))
            fuzz::contractBroken("KTX2 level " + std::to_string(i) + " is inconsistent with level 0");
    }
    return 0;
}
