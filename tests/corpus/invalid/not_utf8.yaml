machine:
  name: pc05
  description: "ÿþ broken"
