/*
 * TEST ONLY, never shipped in an FMU: bcryptprimitives.dll with its one function ProcessPrng,
 * for running the win64 DLLs under Debian bookworm's wine 8.0, which lacks this DLL. Rust's
 * std (1.78 and later) imports ProcessPrng (Windows 10 and later have it) to seed its
 * HashMap keys; this stub fills the buffer from RtlGenRandom (advapi32's SystemFunction036).
 *
 *   x86_64-w64-mingw32-gcc -shared -o bcryptprimitives.dll processprng_stub.c -ladvapi32
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG n = len > 0x10000000 ? 0x10000000 : (ULONG)len;
        if (!SystemFunction036(data, n)) return FALSE;
        data += n;
        len -= n;
    }
    return TRUE;
}
