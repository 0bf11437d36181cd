model M
  model x
  end x;
  Real x = 1;
end M;
