/* Test-only stand-in for bcryptprimitives.dll under wine. Rust's standard library on Windows
 * (x86_64-pc-windows-gnu, Windows 10 and later) takes its random seeds from ProcessPrng in
 * bcryptprimitives.dll, which every Windows since 8 ships but Debian's wine 8.0 does not.
 * python_tests/test_win64.py builds this file into a bcryptprimitives.dll beside the harness
 * executable (the loader looks in the application's folder first); it is never shipped in an
 * FMU. ProcessPrng is implemented with RtlGenRandom (advapi32's SystemFunction036). */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
