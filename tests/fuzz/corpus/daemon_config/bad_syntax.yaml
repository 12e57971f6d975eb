camera:
  width: 640
  height: [1, 2
