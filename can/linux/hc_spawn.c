/* hc_spawn.c: see hc_spawn.h. */
#define _GNU_SOURCE
#include "hc_spawn.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stddef.h>
#include <sys/wait.h>

extern char **environ;

int hc_spawn_wait(const char *const argv[], const char *stdout_path, const char *stderr_path)
{
    return hc_spawn_wait_in(argv, NULL, stdout_path, stderr_path);
}

int hc_spawn_wait_in(const char *const argv[], const char *cwd, const char *stdout_path, const char *stderr_path)
{
    posix_spawn_file_actions_t fa;
    pid_t pid;
    int rc, st;
    if (!argv || !argv[0] || !argv[0][0]) {
        return -EINVAL;
    }
    if ((rc = posix_spawn_file_actions_init(&fa)) != 0) {
        return -rc;
    }
    if (cwd) {
        rc = posix_spawn_file_actions_addchdir_np(&fa, cwd);
    }
    /* the output files are opened after the chdir: relative names are relative to cwd */
    if (rc == 0) {
        rc = posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    }
    if (rc == 0 && stdout_path) {
        rc = posix_spawn_file_actions_addopen(&fa, 1, stdout_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    if (rc == 0 && stderr_path) {
        rc = posix_spawn_file_actions_addopen(&fa, 2, stderr_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    if (rc == 0) {
        /* posix_spawnp's argv is char *const[]: it does not write through it */
        rc = posix_spawnp(&pid, argv[0], &fa, NULL, (char *const *)(void *)argv, environ);
    }
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        return -rc;
    }
    while (waitpid(pid, &st, 0) < 0) {
        if (errno != EINTR) {
            return -errno;
        }
    }
    if (WIFEXITED(st)) {
        return WEXITSTATUS(st);
    }
    return WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -ECHILD;
}
