model M
  Real x[3];
  Real n = time;
equation
  for i in 1:n loop
    x[i] = i;
  end for;
end M;
