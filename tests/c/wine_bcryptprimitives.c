/* TEST-ONLY shim of bcryptprimitives.dll for running the Windows binaries under Wine 8.0.
 *
 * Rust's std (>= 1.78) imports ProcessPrng from bcryptprimitives.dll, which Windows 10 and
 * later provide but Wine 8.0 (Debian bookworm's wine64) does not: without this shim
 * VehicleBridge.dll cannot even be loaded under Wine. It forwards to BCryptGenRandom (bcrypt.dll,
 * which Wine has). The test puts it next to the test programs, in a temporary folder; it must
 * never be shipped in the FMU (tests/python/test_cross_binaries.py checks that it is not).
 *
 * BOOL WINAPI ProcessPrng(PBYTE pbData, SIZE_T cbData): always TRUE on Windows. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x40000000 ? 0x40000000 : (ULONG)len;
        if (BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
