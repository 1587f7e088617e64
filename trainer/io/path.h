/* path.h - the lengths of the names the trainer takes and builds. */
#ifndef RLARM_PATH_H
#define RLARM_PATH_H

#define IO_DIR_MAX 1000  /* a run folder's name (--out), characters */
#define IO_NAME_MAX 4096 /* any other file name given (--tables, --scenario, ...), characters */
/* Every path buffer: a run folder and a file in it ("DIR/trace_<start>.csv",
 * "DIR/tables.bin.tmp.<pid>"), or a given file name, with room to spare. */
#define IO_PATH_MAX (IO_NAME_MAX + 64)

#endif /* RLARM_PATH_H */
