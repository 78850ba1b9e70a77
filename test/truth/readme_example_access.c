/* SPDX-License-Identifier: Apache-2.0 */
/* The README's firmware example as written (generated readme_example.c) and an accessor of its
 * filter instance, static there, from which test_readme_example takes the fence to check. */
#include "readme_example.c"

const imcbf_filter_t *readme_example_filter(void);
const imcbf_filter_t *readme_example_filter(void) { return &filter; }
