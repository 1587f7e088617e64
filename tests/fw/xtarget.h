/* xtarget.h - a probe of the core's arithmetic, run on the host and on the MCU: the
 * two outputs must be equal byte for byte (make check-xtarget). */
#ifndef RLARM_XTARGET_H
#define RLARM_XTARGET_H

/* Emit the probe's lines (hex of every result bit) through emit. */
void xtarget_probe(void (*emit)(const char *line));

#endif /* RLARM_XTARGET_H */
