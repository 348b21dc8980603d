machine:
  name: pc05
---
machine:
  name: second
