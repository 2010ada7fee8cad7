/* without_tmpfile PROGRAM [ARGS...]: runs PROGRAM as on a file system that has neither
 * O_TMPFILE nor RENAME_EXCHANGE (vfat, NFS, many FUSE file systems), by a seccomp filter
 * that fails such open() calls with EOPNOTSUPP and such renameat2() calls with EINVAL, as
 * those file systems do. The robustness tests use it to exercise the renderer's fallback:
 * named temporaries and plain rename().
 *
 * without_tmpfile --no-flink PROGRAM [ARGS...]: O_TMPFILE works, but linkat() by file
 * descriptor (AT_EMPTY_PATH) fails with ENOENT, as for a user without CAP_DAC_READ_SEARCH
 * on kernels before 6.10: the renderer then links its unnamed files through /proc. */
#include <errno.h>
#include <fcntl.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#ifndef RENAME_EXCHANGE
#define RENAME_EXCHANGE (1 << 1)
#endif

#define ARG_LOW(n) offsetof(struct seccomp_data, args[n])

int main(int argc, char** argv) {
    const bool noFlink = argc > 1 && strcmp(argv[1], "--no-flink") == 0;
    if (noFlink) {
        --argc;
        ++argv;
    }
    if (argc < 2) {
        fprintf(stderr, "usage: without_tmpfile [--no-flink] PROGRAM [ARGS...]\n");
        return 2;
    }
#if defined(__x86_64__)
    const unsigned arch = AUDIT_ARCH_X86_64;
#elif defined(__aarch64__)
    const unsigned arch = AUDIT_ARCH_AARCH64;
#else
#error "without_tmpfile: unknown architecture"
#endif
    struct sock_filter withoutTmpfile[] = {
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, arch)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, arch, 1, 0),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_openat, 0, 3),
        /* openat(dirfd, path, flags, mode): flags is argument 2 (its low 32 bits) */
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LOW(2)),
        BPF_JUMP(BPF_JMP | BPF_JSET | BPF_K, __O_TMPFILE & ~O_DIRECTORY, 0, 5),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | EOPNOTSUPP),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_renameat2, 0, 3),
        /* renameat2(olddirfd, old, newdirfd, new, flags): flags is argument 4 */
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LOW(4)),
        BPF_JUMP(BPF_JMP | BPF_JSET | BPF_K, RENAME_EXCHANGE, 0, 1),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | EINVAL),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
    };
    struct sock_filter withoutFlink[] = {
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, arch)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, arch, 1, 0),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_linkat, 0, 3),
        /* linkat(olddirfd, old, newdirfd, new, flags): flags is argument 4 */
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LOW(4)),
        BPF_JUMP(BPF_JMP | BPF_JSET | BPF_K, AT_EMPTY_PATH, 0, 1),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | ENOENT),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
    };
    struct sock_filter* filter = noFlink ? withoutFlink : withoutTmpfile;
    const size_t length = noFlink ? sizeof withoutFlink / sizeof withoutFlink[0]
                                  : sizeof withoutTmpfile / sizeof withoutTmpfile[0];
    struct sock_fprog program = {(unsigned short)length, filter};
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 ||
        prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &program) != 0) {
        fprintf(stderr, "without_tmpfile: cannot install the seccomp filter: %s\n", strerror(errno));
        return 77;
    }
    execv(argv[1], argv + 1);
    fprintf(stderr, "without_tmpfile: cannot run %s: %s\n", argv[1], strerror(errno));
    return 127;
}
