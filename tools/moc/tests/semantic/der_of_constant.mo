model M
  constant Integer pa = 1;
  Real a = der(pa);
end M;
