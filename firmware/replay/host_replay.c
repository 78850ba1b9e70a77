/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file host_replay.c
 * @brief Host build of the replay: the application core on a recorded stream, output lines on
 *        stdout (format in fw_replay.h). Usage: host_replay <stream.bin>
 */
#include <stdio.h>

#include "fw_replay.h"

static int32_t rd(void *ctx, uint8_t *buf, uint32_t n) { return (int32_t)fread(buf, 1, n, (FILE *)ctx); }
static void wr(void *ctx, const char *text, uint32_t len) { fwrite(text, 1, len, (FILE *)ctx); }

int main(int argc, char **argv)
{
    static imcbf_app_t app;
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
    if (argc != 2) {
        fprintf(stderr, "usage: host_replay <stream.bin>\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    const int32_t rc = fw_replay_run(rd, f, wr, stdout, NULL, &app, plan);
    fclose(f);
    if (rc != 0) fprintf(stderr, "host_replay: stream error %d\n", (int)rc);
    return rc == 0 ? 0 : 1;
}
