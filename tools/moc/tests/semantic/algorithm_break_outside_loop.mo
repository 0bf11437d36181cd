model M
  Real x;
algorithm
  x := time;
  break;
end M;
