model M
  Real x[2];
equation
  for i in {{1, 2}, {3, 4}} loop
    x[1] = i;
  end for;
  x[2] = 0;
end M;
