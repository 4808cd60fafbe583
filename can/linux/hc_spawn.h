/* hc_spawn.h: the one way host code starts another program (can/linux/README.md): argv straight
 * to posix_spawnp, never a shell, so no string from a user is ever parsed as shell text.
 *
 *     const char *argv[] = {"lcm2csv", "--stats", log_path, NULL};
 *     int st = hc_spawn_wait(argv, NULL, NULL);   // exit status 0..255, or -errno
 */
#ifndef HC_SPAWN_H
#define HC_SPAWN_H

#ifdef __cplusplus
extern "C" {
#endif

/* Runs argv[0] (searched in PATH when it has no '/') with argv, waits for it. stdout_path /
 * stderr_path, when non-NULL, are created or truncated and receive the child's output. Returns
 * the exit status (0..255), 128 + N when the child died of signal N, or -errno when it could not
 * be started (-ENOENT: no such program). stdin is /dev/null. */
int hc_spawn_wait(const char *const argv[], const char *stdout_path, const char *stderr_path);

/* The same, with the child started in folder cwd (NULL: the caller's; relative output paths are
 * then relative to cwd) and its stdin from /dev/null, as hc_spawn_wait's is. */
int hc_spawn_wait_in(const char *const argv[], const char *cwd, const char *stdout_path, const char *stderr_path);

#ifdef __cplusplus
}
#endif

#endif
