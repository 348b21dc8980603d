# A "billion laughs" alias tree inside a field: nine levels of nine-fold aliases would
# expand to 9^9 nodes.
machine:
  name: pc05
  description: [
    &a [1, 2, 3, 4, 5, 6, 7, 8, 9],
    &b [*a, *a, *a, *a, *a, *a, *a, *a, *a],
    &c [*b, *b, *b, *b, *b, *b, *b, *b, *b],
    &d [*c, *c, *c, *c, *c, *c, *c, *c, *c],
    &e [*d, *d, *d, *d, *d, *d, *d, *d, *d],
    &f [*e, *e, *e, *e, *e, *e, *e, *e, *e],
    &g [*f, *f, *f, *f, *f, *f, *f, *f, *f],
    &h [*g, *g, *g, *g, *g, *g, *g, *g, *g],
    &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]]
