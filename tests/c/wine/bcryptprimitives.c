/* A stand-in for Windows' bcryptprimitives.dll, for running the project's Windows binaries
 * under wine releases that lack it (wine 8.0, Debian 12). Rust's standard library takes its
 * random numbers from ProcessPrng, exported by that DLL on Windows 10 and later; this one
 * answers from BCryptGenRandom, which wine has. Test use only: never shipped in an FMU, and
 * never needed on Windows itself. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
