/*
 * numlist.h - a list of numbers in text, "X" or "X, Y, ...": the one reader of the
 * scenario file's values, the options' number lists and simulate's torque file.
 */
#ifndef RLARM_NUMLIST_H
#define RLARM_NUMLIST_H

/* Exactly n comma-separated finite numbers (strtod's syntax, leading blanks
 * allowed; blanks before each comma and at the end too when spaces != 0) into
 * out[0..n). 0, or -1 when text is anything else (out then partly written). */
int numlist_parse(const char *text, int n, int spaces, double *out);

#endif /* RLARM_NUMLIST_H */
