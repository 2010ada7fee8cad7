/* Runs one command and reports its wall time and peak memory.
 *
 * usage: measure_child RESULT_FILE program [args...]
 *
 * Writes "exit_code maxrss_kib wall_seconds" to RESULT_FILE and exits with the
 * command's exit code (128 + signal number if it was killed).
 *
 * Why not measure straight from Python: Linux carries the peak resident set of
 * the process that calls exec() into the new program's ru_maxrss, and a child
 * spawned by the Python driver starts from the driver's own peak (hundreds of
 * MiB after an image comparison). This launcher is tiny, so the child that it
 * forks starts from about 1 MiB. If the launcher is killed (a time-out), the
 * child is killed too (PR_SET_PDEATHSIG).
 */
#define _GNU_SOURCE
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

int main(int argc, char **argv) {
    struct timespec t0, t1;
    struct rusage usage;
    int status = 0, code;
    pid_t pid, parent;
    FILE *out;

    if (argc < 3) {
        fprintf(stderr, "usage: measure_child RESULT_FILE program [args...]\n");
        return 2;
    }
    parent = getpid();
    clock_gettime(CLOCK_MONOTONIC, &t0);
    pid = fork();
    if (pid < 0) {
        perror("measure_child: fork");
        return 125;
    }
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(125); /* the launcher is already gone */
        execvp(argv[2], argv + 2);
        fprintf(stderr, "measure_child: cannot run %s: %s\n", argv[2], strerror(errno));
        _exit(127);
    }
    while (wait4(pid, &status, 0, &usage) < 0) {
        if (errno != EINTR) {
            perror("measure_child: wait4");
            return 125;
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    code = WIFEXITED(status) ? WEXITSTATUS(status)
                             : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 125;
    out = fopen(argv[1], "w");
    if (!out) {
        perror("measure_child: result file");
        return 125;
    }
    fprintf(out, "%d %ld %.9f\n", code, (long)usage.ru_maxrss,
            (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-9);
    if (fclose(out) != 0) return 125;
    return code;
}
