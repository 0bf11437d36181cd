model M
  constant Real c;
  Real x = 1;
end M;
