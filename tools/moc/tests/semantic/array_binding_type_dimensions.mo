model M
  Real[2] y[3] = {{1, 2}, {3, 4}};
end M;
